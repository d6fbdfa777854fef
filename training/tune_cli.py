"""``rtdenoise tune CONFIG --out DIR [--set key=value ...] [--resume]``: writes DIR/params.yaml."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", type=Path, help="tuning YAML (see configs/tune/)")
    p.add_argument("--out", type=Path, help="run folder (params.yaml, logs, checkpoints); default: run.out")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config value (YAML), e.g. --set optim.steps=20 or --set learn=[sigma_l] "
                        "(repeatable)")
    p.add_argument("--resume", action="store_true", help="continue the run in DIR from DIR/checkpoints/latest.pt, "
                   "exactly (refused where no run was started, or where the run has another config)")
    p.add_argument("--overwrite", action="store_true", help="start again in a DIR that holds a run (without it, or "
                   "--resume, such a folder is refused)")


def run(args: argparse.Namespace) -> int:
    from rtdenoise.errors import ConfigError

    from .tune import load_tune_config, tune

    if args.resume and args.overwrite:
        raise ConfigError("--resume continues a run, --overwrite starts it again: give one of them")
    cfg = load_tune_config(args.config, list(args.overrides) + ([f"run.out={args.out}"] if args.out else []))
    r = tune(cfg, resume=args.resume, overwrite=args.overwrite, source=str(args.config))
    print(f"tuned {cfg.method} for {r['steps']} steps ({r['skipped']} skipped): loss {r['first_loss']:.4f} -> "
          f"{r['last_loss']:.4f}; params: {r['out']}")
    for which, res in (r["val"] or {}).items():
        for s, m in res.items():
            print(f"  val {which:<8s} {s:<24s} psnr {m['psnr']:.2f}  temporal {m['temporal']:.4f}")
    return 0
