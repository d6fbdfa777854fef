"""The cross-bilateral's declared-sample-count blend (docs/DENOISERS.md, "Declared sample count").

    rtdenoise render configs/data/spp_sweep.yaml --out out/spp_sweep    # about 1 minute
    python benchmarks/declared_spp.py sweep out/spp_sweep               # mean PSNR by spp and noise_to_bias
    rtdenoise render configs/data/spp_truth.yaml --out out/spp_truth    # about 2 minutes
    python benchmarks/declared_spp.py truth out/spp_truth               # converged inputs vs a 4096-spp reference

``sweep``: every sequence NAME_sppK under the folder, denoised at each noise_to_bias with its declared K (the
default is the argmax of the mean over K). ``truth``: inputs rendered at 64-1024 spp, declared at their true
count, against 4096-spp references: is what the blend takes away from a converged render noise (the output is
closer to the reference than its input) or detail (further)?
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import torch

from rtdenoise.denoise import method as method_module
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.metrics import psnr
from rtdenoise.sequence import Sequence

RATIOS = (30.0, 60.0, 100.0, 150.0, 300.0, 1e6)


def sequences(root: Path) -> list[tuple[int, Sequence]]:
    seqs = [(int(d.name.rsplit("spp", 1)[1]), Sequence(d)) for d in sorted(root.iterdir())
            if (d / "sequence.json").exists() and "spp" in d.name]
    if not seqs:
        raise SystemExit(f"{root}: no NAME_sppK sequences (render configs/data/spp_sweep.yaml there)")
    return seqs


def outputs(seq: Sequence, noise_to_bias: float) -> list[torch.Tensor]:
    """The bilateral over ``seq`` at this ``noise_to_bias``, with the sequence's own declared spp."""
    d = Denoiser("bilateral", method_module("bilateral").Params(noise_to_bias=noise_to_bias))
    return [o for _, o, _ in d.run_sequence(seq)]


def sweep(root: Path) -> None:
    seqs = sequences(root)
    counts = sorted({k for k, _ in seqs})
    got = defaultdict(list)
    for k, seq in seqs:
        refs = [seq.reference(i).color for i in range(len(seq))]
        got[(k, "noisy")] += [float(psnr(seq.frame(i, channels=["color"]).color, r)) for i, r in enumerate(refs)]
        for ratio in RATIOS:
            got[(k, ratio)] += [float(psnr(o, r)) for o, r in zip(outputs(seq, ratio), refs)]
    mean = lambda v: sum(v) / len(v)
    print("mean PSNR (dB) over", len({s.path.name.rsplit("_spp", 1)[0] for _, s in seqs}), "scenes, by declared spp")
    print(f"{'noise_to_bias':>14s} " + " ".join(f"{'spp ' + str(k):>8s}" for k in counts) + f" {'mean':>8s}")
    print(f"{'noisy input':>14s} " + " ".join(f"{mean(got[(k, 'noisy')]):8.3f}" for k in counts))
    for ratio in RATIOS:
        row = [mean(got[(k, ratio)]) for k in counts]
        label = "1e6 (blur)" if ratio == 1e6 else f"{ratio:g}"
        print(f"{label:>14s} " + " ".join(f"{v:8.3f}" for v in row) + f" {mean(row):8.3f}")


def truth(root: Path) -> None:
    print(f"{'sequence':28s} {'input':>7s} {'blur':>7s} {'blend':>7s} {'change':>7s}   (dB vs the reference; "
          "change: blend vs its input)")
    default = float(method_module("bilateral").Params().noise_to_bias)
    for _, seq in sequences(root):
        blends, blurs = outputs(seq, default), outputs(seq, 1e6)
        for i, (blend, blur) in enumerate(zip(blends, blurs)):
            r, x = seq.reference(i).color, seq.frame(i, channels=["color"]).color
            print(f"{seq.path.name + f' frame {i}':28s} {float(psnr(x, r)):7.2f} {float(psnr(blur, r)):7.2f} "
                  f"{float(psnr(blend, r)):7.2f} {float(psnr(blend, x)):7.2f}")


def main() -> None:
    torch.set_num_threads(1)
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("what", choices=("sweep", "truth"))
    p.add_argument("folder", type=Path)
    a = p.parse_args()
    (sweep if a.what == "sweep" else truth)(a.folder)


if __name__ == "__main__":
    main()
