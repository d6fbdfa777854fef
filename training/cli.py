"""``rtdenoise train CONFIG [--set key=value ...] [--resume]`` (single process or under torchrun)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", type=Path, help="training YAML (see configs/train/)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config value, e.g. --set optim.steps=100 (repeatable)")
    p.add_argument("--resume", action="store_true", help="continue the run in run.out from its latest checkpoint, "
                   "exactly (refused where no run was started, or where the run has another config)")
    p.add_argument("--overwrite", action="store_true", help="start again in a run.out that holds a run (without "
                   "it, or --resume, such a folder is refused)")
    p.add_argument("--out", type=Path, help="shortcut for --set run.out=DIR")


def run(args: argparse.Namespace) -> int:
    from rtdenoise.errors import ConfigError

    from .config import load_config
    from .train import train

    if args.resume and args.overwrite:
        raise ConfigError("--resume continues a run, --overwrite starts it again: give one of them")
    overrides = list(args.overrides) + ([f"run.out={args.out}"] if args.out else [])
    cfg = load_config(args.config, overrides)
    summary = train(cfg, resume=args.resume, overwrite=args.overwrite, source=str(args.config))
    if summary.get("last_loss") is not None:
        print(f"trained {summary['steps']} steps in {summary['wall_s']:.1f} s: loss {summary['first_loss']:.4f} -> "
              f"{summary['last_loss']:.4f}; model: {Path(cfg.run.out) / 'model.pt'}")
    return 0
