"""How much of a method's squared error lies next to emitters (the aliased emitter edges TAA removes).

    python benchmarks/error_near_emitters.py out/data/val96/diffuse_box_x1 bilateral svgf neural

Per method: the mean tonemapped squared error over all frames, the share of it within ``--radius`` pixels of an
emissive pixel, and the PSNR of the mean error with and without those pixels (docs/DENOISERS.md, "TAA after the
denoiser").
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import torch
import torch.nn.functional as F

from rtdenoise.app.methods import run_method
from rtdenoise.metrics import tonemap
from rtdenoise.sequence import Sequence


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sequence", type=Path)
    ap.add_argument("methods", nargs="+")
    ap.add_argument("--radius", type=int, default=2, help="pixels around an emitter counted as its edge")
    a = ap.parse_args()
    torch.set_num_threads(1)
    seq = Sequence(a.sequence)
    emission = [f.emission for f in seq.frames(channels=["emission"])]
    for m in a.methods:
        total = near = 0.0
        for (i, out, _), e in zip(run_method(m, seq)[0], emission):
            err = (tonemap(out) - tonemap(seq.reference(i).color)).pow(2).mean(1, keepdim=True)
            k = 2 * a.radius + 1
            mask = F.max_pool2d((e.sum(1, keepdim=True) > 0).float(), k, 1, a.radius)
            total += float(err.mean())
            near += float((err * mask).mean())
        n = len(emission)
        print(f"{m:14s} mse {total / n:.3e}  share within {a.radius} px of an emitter {near / total:.0%}  "
              f"PSNR {10 * math.log10(n / total):.2f} dB, without those pixels {10 * math.log10(n / (total - near)):.2f} dB")


if __name__ == "__main__":
    main()
