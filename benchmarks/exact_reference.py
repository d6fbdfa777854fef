"""An exact reference through each classical method: PSNR of the output against its own input (docs/DENOISERS.md).

    python benchmarks/exact_reference.py            # every method at its defaults, and ReLAX with NRD's pre-pass

The conformance room's 256-spp reference of frame 0 is fed as the colour of a static view (frame 0's G-buffers,
zero motion) for 60 frames, as tests/test_denoise_invariants.py does; printed: the first and the last frame.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import torch

from rtdenoise.denoise import method as method_module
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.metrics import psnr
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).resolve().parents[1] / "tests" / "data" / "conformance" / "room_x1"
CASES = [("bilateral", {}, None), ("bilateral", {}, 1), ("bilateral", {}, 10**6),
         ("svgf", {}, None), ("asvgf", {}, None), ("relax", {}, None),
         ("relax", {"prepass_radius_diffuse": 30.0, "prepass_radius_specular": 50.0}, None)]


def main() -> None:
    torch.set_num_threads(1)
    seq = Sequence(ROOM)
    ref = seq.reference(0, channels=("color", "diffuse", "specular"))
    for name, over, spp in CASES:
        d = Denoiser(name, method_module(name).Params(**over))
        f = seq.frame(0)  # every channel: each method reads what it needs
        f = dataclasses.replace(f, color=ref.color, diffuse=ref.diffuse, specular=ref.specular,
                                reshade=ref.color, motion=torch.zeros_like(f.motion))
        f.extras = {"spp": seq.meta.reference_spp if spp is None else spp}  # what the input is: a 256-spp render
        with torch.no_grad():
            outs, _ = d([dataclasses.replace(f, index=i) for i in range(60)])
        said = f"spp {seq.meta.reference_spp if spp is None else spp}"
        print(f"{name:9s} {str(over or 'defaults'):62s} {said:12s} frame 0 {float(psnr(outs[0], ref.color)):5.1f} dB, "
              f"frame 59 {float(psnr(outs[-1], ref.color)):5.1f} dB")


if __name__ == "__main__":
    main()
