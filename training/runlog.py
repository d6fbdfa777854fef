"""What a run shows while it works: tqdm with loss and steps/s, a JSONL log, TensorBoard scalars and images."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

import torch
from tqdm import tqdm


def keep_log_until(path: Path, step: int) -> None:
    """Cut ``log.jsonl`` back to the records of steps <= ``step`` (the checkpoint a run resumes from; 0: a new run):
    the steps a killed run logged after its last checkpoint are run again, and each step is logged once. A line
    cut short by the kill goes too."""
    if not path.exists():
        return
    kept = []
    for line in path.read_text().splitlines():
        try:
            rec = json.loads(line)
        except ValueError:
            continue
        if isinstance(rec, dict) and isinstance(rec.get("step"), int) and rec["step"] <= step and step > 0:
            kept.append(line + "\n")
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(kept))
    os.replace(tmp, path)


class RunLog:
    def __init__(self, out: Path, total: int, start: int = 0, tensorboard: bool = True, enabled: bool = True, desc: str = "train"):
        self.enabled = enabled
        self.out = Path(out)
        self.t0 = time.perf_counter()
        self.start = start
        self.bar = tqdm(total=total, initial=start, desc=desc, disable=not enabled, dynamic_ncols=True)
        self.jsonl = None
        if enabled:
            keep_log_until(self.out / "log.jsonl", start)
            self.jsonl = open(self.out / "log.jsonl", "a")
        self.tb = None
        if enabled and tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            self.tb = SummaryWriter(str(self.out / "tb"))

    def steps_per_s(self, step: int) -> float:
        return (step - self.start) / max(time.perf_counter() - self.t0, 1e-9)

    def step(self, step: int, scalars: dict[str, float], write: bool) -> None:
        if not self.enabled:
            return
        self.bar.update(1)
        if write:
            rec = {"step": step, **{k: float(v) for k, v in scalars.items()}, "steps_per_s": self.steps_per_s(step)}
            self.bar.set_postfix(loss=f"{scalars.get('loss', float('nan')):.4f}", it_s=f"{rec['steps_per_s']:.2f}")
            self.jsonl.write(json.dumps(rec) + "\n")
            self.jsonl.flush()
            if self.tb:
                for k, v in scalars.items():
                    self.tb.add_scalar(f"train/{k}", float(v), step)

    def record(self, step: int, kind: str, values: dict[str, Any]) -> None:
        if not self.enabled:
            return
        self.jsonl.write(json.dumps({"step": step, "kind": kind, **values}) + "\n")
        self.jsonl.flush()
        if self.tb:
            for k, v in values.items():
                if isinstance(v, (int, float)):
                    self.tb.add_scalar(f"{kind}/{k}", float(v), step)

    def image(self, step: int, tag: str, img_chw: torch.Tensor) -> None:
        if self.tb:
            from rtdenoise.metrics import tonemap

            self.tb.add_image(tag, tonemap(img_chw[None])[0].clamp(0, 1), step)

    def close(self) -> None:
        if self.enabled:
            self.bar.close()
            self.jsonl.close()
            if self.tb:
                self.tb.close()
