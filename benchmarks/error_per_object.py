"""Where a method's error sits, per first-hit object (docs/DENOISERS.md "Factors of absent lobes").

For one sequence and each method spec (``METHOD`` or ``METHOD:KEY=VALUE,KEY=VALUE``, parameter overrides), prints
the squared error of the tonemapped output x / (1 + x) against the reference, summed over the sequence's frames
per ``object_id`` of the pixel (at 2x the input's ids, nearest-upsampled), and each object's share of the
reference's light and mean output / mean reference there, with each object's mean roughness, albedo and specular
albedo, so a loss on a mirror or a glass sphere, or an excess on an emitter, shows as such.

    python benchmarks/error_per_object.py out/data/val96/mirror_glass_x1 relax relax:factor_presence=false svgf
"""

from __future__ import annotations

import argparse
import collections
from pathlib import Path

import torch
import torch.nn.functional as F
import yaml

from rtdenoise.app.methods import run_method
from rtdenoise.sequence import Sequence


def tonemap(x: torch.Tensor) -> torch.Tensor:
    x = x.clamp_min(0)
    return x / (1 + x)


def parse_spec(spec: str) -> tuple[str, dict | None]:
    method, _, kv = spec.partition(":")
    over = {k: yaml.safe_load(v) for k, v in (a.split("=", 1) for a in kv.split(",") if a)}
    return method, over or None


def object_ids(seq: Sequence, index: int, size: tuple[int, int]) -> torch.Tensor:
    oid = seq.frame(index).object_id
    if oid is None:
        raise SystemExit(f"{seq.path}: frame {index} has no object_id channel")
    return F.interpolate(oid.float(), size=size, mode="nearest")[0, 0].long()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sequence", type=Path)
    ap.add_argument("methods", nargs="+", help="METHOD or METHOD:KEY=VALUE,KEY=VALUE")
    a = ap.parse_args()
    seq = Sequence(a.sequence)
    f = seq.frame(0)
    ids = f.object_id[0, 0].long()
    for o in ids.unique().tolist():
        m = ids == o
        desc = [f"object {o}: {int(m.sum())} px"]
        for name in ("roughness", "albedo", "specular_albedo"):
            t = getattr(f, name)
            if t is not None:
                desc.append(f"{name} {float(t[0][:, m].mean()):.2f}")
        print(", ".join(desc))
    for spec in a.methods:
        method, over = parse_spec(spec)
        frames, _ = run_method(method, seq, overrides=over)
        err, light, ref_light = collections.Counter(), collections.Counter(), collections.Counter()
        for i, (_, out, _) in enumerate(frames):
            ref = seq.reference(i).color
            e = ((tonemap(out) - tonemap(ref)) ** 2).sum(1)[0]
            ids = object_ids(seq, i, tuple(out.shape[-2:]))
            for o in ids.unique().tolist():
                m = ids == o
                err[o] += float(e[m].sum())
                light[o] += float(out.mean(1)[0][m].sum())
                ref_light[o] += float(ref.mean(1)[0][m].sum())
        total = sum(ref_light.values())
        per = ", ".join(f"{o}: {v:.1f} (light {ref_light[o] / total:.3f}, output / reference "
                        f"{light[o] / max(ref_light[o], 1e-12):.3f})" for o, v in sorted(err.items()))
        print(f"{spec}: {per}; total {sum(err.values()):.1f}", flush=True)


if __name__ == "__main__":
    main()
