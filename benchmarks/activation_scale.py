"""Largest |activation| after each block of a network and its largest KPN blend weight, on one real frame:
how a collapsed training run (exploded activations, a saturated kernel softmax) is told from a healthy one.

    python benchmarks/activation_scale.py MODEL.pt out/data/val96/diffuse_box_x1 [--frame 2]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch

from rtdenoise.models.infer import load_model, sequence_channels
from rtdenoise.sequence import Sequence

BLOCKS = ("lr_enc", "enc1", "enc2", "enc3", "dec2", "dec1", "head")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model", type=Path)
    ap.add_argument("sequence", type=Path)
    ap.add_argument("--frame", type=int, default=2, help="frame measured (the ones before it run as history)")
    a = ap.parse_args()
    torch.set_num_threads(1)
    net = load_model(a.model)
    seq = Sequence(a.sequence)
    seen: dict[str, torch.Tensor] = {}
    for name in BLOCKS:
        getattr(net, name).register_forward_hook(lambda m, i, o, name=name: seen.__setitem__(name, o.detach()))
    state = None
    with torch.no_grad():
        for f in seq.frames(channels=sequence_channels(net.cfg, seq)):
            _, state = net(f, state, seq.meta.output_size)
            if f.index == a.frame:
                break
    print(f"{a.model} ({net.cfg.size}), frame {a.frame} of {a.sequence.name}")
    for name in BLOCKS:
        print(f"  {name:7s} max |activation| {float(seen[name].abs().max()):12.1f}")
    if net.cfg.output == "kpn":
        w = torch.softmax(seen["head"][:, : net.n_candidates], 1)
        names = (["warped history"] if net.cfg.recurrent else []) + ["splat", "bilinear input", "own colour"]
        share = [float((w.argmax(1) == k).float().mean()) for k in range(len(names))]
        print(f"  KPN: largest blend weight {float(w.max()):.6f}, pixels with a weight > 0.999: "
              f"{float((w.max(1).values > 0.999).float().mean()):.1%}; heaviest candidate: "
              + ", ".join(f"{n} {x:.0%}" for n, x in zip(names, share)))


if __name__ == "__main__":
    main()
