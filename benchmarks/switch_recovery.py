"""Light-switch recovery from a bench's results.json: for each method on each ``light_switch_x*`` sequence, the
frames after the switch until the per-frame PSNR is back within 1 dB of that method's own level just before it
(the mean of the three frames before the switch; a light switching on changes the image, so the level after
is compared with the level before, not with a converged reference), and the PSNR at the switch frame.

    python benchmarks/switch_recovery.py out/bench_asvgf_gradients/results.json [--switch-at 8]

The val light switch (configs/data/val96.yaml) switches at frame 8.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def recovery(per_frame: list[float], switch_at: int, within_db: float = 1.0) -> tuple[int | None, float]:
    """(frames from the switch until PSNR >= the pre-switch level - ``within_db``; None: not within the sequence,
    PSNR at the switch frame)."""
    before = sum(per_frame[switch_at - 3:switch_at]) / 3
    for k, p in enumerate(per_frame[switch_at:]):
        if p >= before - within_db:
            return k, per_frame[switch_at]
    return None, per_frame[switch_at]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("--switch-at", type=int, default=8)
    args = ap.parse_args()
    doc = json.loads(args.results.read_text())
    print("| sequence | method | frames to recover (within 1 dB) | PSNR at the switch | mean PSNR after |")
    print("|---|---|---|---|---|")
    for name, seq in sorted(doc["sequences"].items()):
        if not name.startswith("light_switch"):
            continue
        for method, r in seq["methods"].items():
            psnr = [f["psnr"] for f in r["per_frame"]]
            k, at = recovery(psnr, args.switch_at)
            after = sum(psnr[args.switch_at:]) / len(psnr[args.switch_at:])
            print(f"| {name} | {method} | {'not within the sequence' if k is None else k} | {at:.2f} | {after:.2f} |")


if __name__ == "__main__":
    main()
