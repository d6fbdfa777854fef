"""``make demo``: the whole pipeline on a built-in default.

render the smoke sequences (configs/data/smoke.yaml) -> validate them -> tune SVGF for a few steps
(configs/tune/smoke.yaml) -> bench every method, the tuned SVGF and the committed networks included
(configs/bench/smoke.yaml) -> print the table and where the report is.
"""

from __future__ import annotations

import argparse
import logging
import sys
import time
from pathlib import Path

from rtdenoise.validate import validate_sequence

from .cli import main as cli_main
from .resources import CONFIGS
log = logging.getLogger("rtdenoise.app.demo")


def step(title: str) -> float:
    print(f"\n== {title}", flush=True)
    return time.perf_counter()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/demo"))
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    out = args.out
    data = out / "data"
    t_all = time.perf_counter()

    t = step("render the smoke sequences (Mitsuba 3)")
    if cli_main(["render", str(CONFIGS / "data/smoke.yaml"), "--out", str(data)]) != 0:
        return 1
    seqs = sorted(p.parent for p in data.glob("*/sequence.json"))
    print(f"{len(seqs)} sequences in {time.perf_counter() - t:.1f} s -> {data}")

    step("validate (format v1)")
    for s in seqs:
        rep = validate_sequence(s)
        print(rep.summary() if not rep.ok else rep.summary().splitlines()[0])
        if not rep.ok:
            return 1

    tuned = out / "tune_svgf"
    t = step("tune SVGF by gradient descent (a few steps)")
    rc = cli_main(["tune", str(CONFIGS / "tune/smoke.yaml"), "--out", str(tuned), "--overwrite",
                   "--set", f"data.train=[{data / 'smoke_x1'}]", "--set", f"data.val=[{data / 'smoke_x1'}]",
                   "--set", "data.renders=[]"])
    if rc != 0:
        return 1
    print(f"tuned in {time.perf_counter() - t:.1f} s -> {tuned / 'params.yaml'}")

    t = step("bench every method side by side")
    bench_out = out / "bench"
    overrides = [f"sequences=[{', '.join(str(s) for s in seqs)}]", "renders=[]"]
    if (tuned / "params.yaml").exists():
        from .bench import load_bench_config

        cfg = load_bench_config(CONFIGS / "bench/smoke.yaml", overrides)
        methods = [m.model_dump(mode="json") for m in cfg.methods]
        methods.append({"name": "svgf-tuned", "method": "svgf", "params": str(tuned / "params.yaml")})
        import yaml

        overrides.append("methods=" + yaml.safe_dump(methods, default_flow_style=True).strip())
    if cli_main(["bench", str(CONFIGS / "bench/smoke.yaml"), "--out", str(bench_out), "--overwrite", *sum((["--set", o] for o in overrides), [])]) != 0:
        return 1
    import csv

    rows = list(csv.DictReader(open(bench_out / "results.csv")))
    print(f"{'sequence':<12s} {'method':<16s} {'PSNR dB':>8s} {'SSIM':>6s} {'FLIP':>6s} {'temporal':>9s} {'ms/frame':>9s}")
    for r in rows:
        print(f"{r['sequence']:<12s} {r['method']:<16s} {float(r['psnr']):8.2f} {float(r['ssim']):6.3f} "
              f"{float(r['flip']):6.3f} {float(r['temporal']):9.4f} {float(r['ms_per_frame']):9.1f}")
    print(f"(all tables: {bench_out / 'tables.md'})")
    report = bench_out / "report.html"
    print(f"done in {time.perf_counter() - t_all:.0f} s.")
    print(f"outputs: {data} (sequences), {bench_out}/results.json, tables.md, pareto.png, crops/"
          + (f"\nreport: {report}" if report.exists() else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
