"""``rtdenoise render CONFIG --out DIR [--scene FILE.xml] [--shard i/n]``: one sequence folder per config entry.

Mitsuba is imported inside ``run`` so that ``rtdenoise --help`` stays fast.
"""

from __future__ import annotations

import argparse
import logging
import re
from pathlib import Path

log = logging.getLogger(__name__)


def _shard(text: str) -> tuple[int, int]:
    m = re.fullmatch(r"(\d+)/(\d+)", text)
    if not m or not (0 <= int(m.group(1)) < int(m.group(2))):
        raise argparse.ArgumentTypeError(f"--shard {text!r}: expected i/n with 0 <= i < n, e.g. 0/4")
    return int(m.group(1)), int(m.group(2))


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", type=Path, help="render YAML (configs/data/*.yaml)")
    p.add_argument("--out", type=Path, required=True, help="output folder; writes OUT/<name>/sequence.json per entry")
    p.add_argument("--scene", type=Path, default=None, help="a Mitsuba XML scene rendered with each entry's camera path")
    p.add_argument("--shard", type=_shard, default=(0, 1), metavar="i/n",
                   help="render every n-th (sequence, frame) starting at i; shards may run at once on one --out")
    p.add_argument("--only", nargs="*", default=None, metavar="NAME", help="render only these sequence names")
    p.add_argument("--variant", default=None, help="Mitsuba variant (default: llvm_ad_rgb, else scalar_rgb)")
    p.add_argument("--no-progress", action="store_true", help="no tqdm bar")
    p.add_argument("--overwrite", action="store_true", help="render again from scratch a sequence folder that holds "
                   "frames of another config (without it such a folder is refused; one of this config resumes)")


def run(args: argparse.Namespace) -> int:
    from .missing import render_config

    r = render_config(args.config, args.out, args.scene, args.shard, args.only, args.variant,
                      progress=not args.no_progress, overwrite=args.overwrite)
    rate = r["rendered"] / r["seconds"] if r["seconds"] > 0 else 0.0
    print(f"rendered {r['rendered']} frames ({r['skipped']} already done) in {r['seconds']:.1f} s "
          f"({rate:.2f} frames/s, {r['variant']}); {r['sequences_complete']}/{r['sequences']} sequences complete in {args.out}")
    return 0
