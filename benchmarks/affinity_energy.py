"""Where the affinity network's light goes, stage by stage (docs/MODELS.md "Energy of the learnt kernels").

For each sequence, the committed network (or ``--model``) runs with its runtime settings (``--set KEY=VALUE``,
e.g. ``energy_radius=0``); per frame it prints the mean surface illumination of the input L, of the reprojected
and kernel-filtered history H (over the pixels that have one), of the temporal blend T and of the a-trous output
S (after its energy rescale, if any), and the output's energy (mean output / mean reference); then the mean over
frames 4+ of each a-trous level's output / input light.

    python benchmarks/affinity_energy.py out/data/real_scenes/dining-room_x1 --set energy_radius=0

Instrumentation only: the network's own functions are wrapped for the run (they compute what they always do).
"""

from __future__ import annotations

import argparse
import collections
from pathlib import Path

import torch
import yaml

import rtdenoise.models.affinity as affinity
from rtdenoise.app.methods import run_method
from rtdenoise.sequence import Sequence


def surface_mean(x: torch.Tensor, hit: torch.Tensor) -> float:
    m = hit > 0
    return float(x.mean(1, keepdim=True)[m].mean()) if m.any() else 0.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sequences", type=Path, nargs="+")
    ap.add_argument("--model", default=None)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE, a runtime setting of the network")
    a = ap.parse_args()
    overrides = {k: yaml.safe_load(v) for k, v in (s.split("=", 1) for s in a.set)}

    rec: dict = {}
    demodulate, atrous, forward = affinity.demodulate, affinity.atrous_affinity, affinity.remodulate
    temporal = affinity.temporal_kernel

    def demodulate_w(*args, **kw):
        d = demodulate(*args, **kw)
        rec["frame"] = {"L": surface_mean(d.illumination, d.guide.hit), "hit": d.guide.hit, "levels": []}
        return d

    def temporal_w(history, confidence, *args):
        y = temporal(history, confidence, *args)
        rec["frame"]["H"] = surface_mean(y, rec["frame"]["hit"] * (confidence > 0))
        return y

    def atrous_w(x, features, bandwidth, centre, hit, step, kernel):
        y = atrous(x, features, bandwidth, centre, hit, step, kernel)
        f = rec["frame"]
        if not f["levels"]:
            f["T"] = surface_mean(x, hit)
        f["levels"].append((step, surface_mean(y, hit) / max(surface_mean(x, hit), 1e-12)))
        return y

    def remodulate_w(filtered, *args, **kw):
        rec["frame"]["S"] = surface_mean(filtered[0], rec["frame"]["hit"])
        rec.setdefault("frames", []).append(rec["frame"])
        return forward(filtered, *args, **kw)

    affinity.demodulate, affinity.atrous_affinity, affinity.remodulate = demodulate_w, atrous_w, remodulate_w
    affinity.temporal_kernel = temporal_w
    try:
        for path in a.sequences:
            seq = Sequence(path)
            rec.clear()
            frames, _ = run_method("neural", seq, model=a.model, overrides=overrides or None)
            outs = [o for _, o, _ in frames]
            print(f"{path.name} {' '.join(a.set)}")
            for i, (f, o) in enumerate(zip(rec["frames"], outs)):
                energy = float(o.mean()) / max(float(seq.reference(i).color.mean()), 1e-12)
                print(f"  frame {i:2d}  L {f['L']:.4f}  H {f['H']:.4f}  T {f['T']:.4f}  S {f['S']:.4f}"
                      f"  energy {energy:.3f}")
            per = collections.defaultdict(list)
            for f in rec["frames"][4:]:
                for step, r in f["levels"]:
                    per[step].append(r)
            print("  levels (step: light out / in, frames 4+): "
                  + "  ".join(f"{s}: {sum(v) / len(v):.3f}" for s, v in sorted(per.items())))
    finally:
        affinity.demodulate, affinity.atrous_affinity, affinity.remodulate = demodulate, atrous, forward
        affinity.temporal_kernel = temporal


if __name__ == "__main__":
    main()
