"""ReLAX alone over the six val families at scales 1 and 2: mean PSNR and temporal error per family, per-frame PSNR
(the light switch's recovery), written as JSON; the bench's own ``run_one`` (FLIP off).

    python benchmarks/relax_val.py out/data/val96 out/relax_defaults.json
    python benchmarks/relax_val.py out/data/val96 out/relax_clamp_only.json antilag_acceleration=0 antilag_reset=0

Each KEY=VALUE (value in YAML) overrides a ReLAX parameter. docs/DENOISERS.md "ReLAX against NRD" was measured so.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch
import yaml

from rtdenoise.app.bench import MethodSpec, run_one
from rtdenoise.sequence import Sequence

FAMILIES = ["diffuse_box", "glossy_gallery", "mirror_glass", "small_lights", "disocclusion", "light_switch"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("data", type=Path, help="folder of the val sequences (FAMILY_x1, FAMILY_x2)")
    ap.add_argument("out", type=Path, help="JSON file to write")
    ap.add_argument("overrides", nargs="*", help="KEY=VALUE ReLAX parameter overrides")
    args = ap.parse_args()
    torch.set_num_threads(1)
    overrides = {k: yaml.safe_load(v) for k, v in (a.split("=", 1) for a in args.overrides)}
    spec = MethodSpec(name="relax", method="relax", overrides=overrides)
    res = {"overrides": overrides, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "rows": {}}
    t0 = time.time()
    for scale in (1, 2):
        for fam in FAMILIES:
            r, _ = run_one(spec, Sequence(args.data / f"{fam}_x{scale}"), 1, False)
            res["rows"][f"{fam}_x{scale}"] = {**{k: r["mean"][k] for k in ("psnr", "ssim", "temporal", "energy")},
                                              "per_frame_psnr": [f["psnr"] for f in r["per_frame"]]}
            print(f"{fam}_x{scale}: psnr {r['mean']['psnr']:.2f} temporal {r['mean']['temporal']:.4f}", flush=True)
        rows = [res["rows"][f"{f}_x{scale}"] for f in FAMILIES]
        res[f"mean_x{scale}"] = {k: sum(r[k] for r in rows) / len(rows) for k in ("psnr", "temporal")}
        print(f"mean {scale}x: psnr {res[f'mean_x{scale}']['psnr']:.3f} temporal "
              f"{res[f'mean_x{scale}']['temporal']:.4f}", flush=True)
    res["wall_s"] = time.time() - t0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
