"""Checkpoints that resume exactly: model, optimiser, scheduler, step and every RNG state (shared by train and tune)."""

from __future__ import annotations

import json
import os
import random
from pathlib import Path
from typing import Any

import numpy as np
import torch


def rng_state() -> dict[str, Any]:
    return {"torch": torch.get_rng_state(), "numpy": np.random.get_state(), "python": random.getstate()}


def set_rng_state(s: dict[str, Any]) -> None:
    torch.set_rng_state(s["torch"])
    np.random.set_state(s["numpy"])
    random.setstate(s["python"])


def save_checkpoint(path: Path, step: int, model: torch.nn.Module, optimizer=None, scheduler=None, **extra) -> Path:
    """Atomically write ``path`` (temp + rename) and point ``latest.pt`` beside it at it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    blob = {
        "step": step,
        "model": model.state_dict(),
        "optimizer": optimizer.state_dict() if optimizer is not None else None,
        "scheduler": scheduler.state_dict() if scheduler is not None else None,
        "rng": rng_state(),
        **extra,
    }
    tmp = path.with_name(path.name + ".tmp")
    torch.save(blob, tmp)
    os.replace(tmp, path)
    latest = path.parent / "latest.pt"
    tmp = latest.with_name("latest.pt.tmp")
    torch.save(blob, tmp)
    os.replace(tmp, latest)
    return path


def load_checkpoint(path: Path, model: torch.nn.Module, optimizer=None, scheduler=None, restore_rng: bool = True) -> dict:
    blob = torch.load(path, map_location="cpu", weights_only=False)
    model.load_state_dict(blob["model"])
    if optimizer is not None and blob.get("optimizer") is not None:
        optimizer.load_state_dict(blob["optimizer"])
    if scheduler is not None and blob.get("scheduler") is not None:
        scheduler.load_state_dict(blob["scheduler"])
    if restore_rng and "rng" in blob:
        set_rng_state(blob["rng"])
    return blob


RUN_FILES = ("checkpoints", "log.jsonl", "tb", "config.yaml", "curves.png")  # what a run writes besides its result


def checkpoint_steps(run: Path) -> list[int]:
    return sorted(int(p.stem.removeprefix("step_")) for p in (Path(run) / "checkpoints").glob("step_*.pt")
                  if p.stem.removeprefix("step_").isdigit())


def _settings_that_make_another_run(cfg: dict) -> dict:
    """A run's config without what may change between the invocations of one run (how often to log, checkpoint and
    score, when to stop this invocation, threads and workers)."""
    cfg = json.loads(json.dumps(cfg))
    for key in ("stop_after", "out", "log_every", "checkpoint_every", "val_every", "tensorboard", "threads"):
        cfg.get("run", {}).pop(key, None)
    cfg.get("data", {}).pop("workers", None)
    return cfg


def _differences(a, b, prefix: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) for d in _differences(a.get(k), b.get(k), f"{prefix}{k}.")]
    return [] if a == b else [prefix.rstrip(".")]


def prepare_run_folder(out: Path, config: dict, resume: bool, overwrite: bool, result: str, what: str) -> None:
    """Check a run folder before any work, so a finished run is never overwritten and ``--resume`` never starts
    from scratch by mistake:

    - without ``--resume``: a folder that holds a run (``result`` or checkpoints) is refused, or with ``overwrite``
      its run files are removed;
    - with ``--resume``: a folder where no run was started (no ``config.yaml``: a mistyped ``--out``?) is refused, and
      so is one whose run has another config (``config`` differs in more than the per-invocation settings).
    """
    from rtdenoise.errors import NothingToResumeError, OutputExistsError

    out = Path(out)
    steps = checkpoint_steps(out)
    if resume:
        saved = out / "config.yaml"
        if not saved.is_file():
            raise NothingToResumeError(f"{out}: no {what} there to resume (no config.yaml; is --out right?); run "
                                       f"without --resume to start a new one")
        import yaml

        diff = _differences(_settings_that_make_another_run(yaml.safe_load(saved.read_text()) or {}),
                            _settings_that_make_another_run(config))
        if diff:
            raise OutputExistsError(f"{out}: its {what} has another config ({', '.join(diff[:6])} differ from "
                                    f"{saved}); resume it with that config, or give --overwrite instead of --resume "
                                    f"to start again")
        return
    there = ([result] if (out / result).exists() else []) + ([f"checkpoints to step {steps[-1]}"] if steps else [])
    if there and not overwrite:
        raise OutputExistsError(f"{out}: holds a {what} ({', '.join(there)}); give --resume to continue it or "
                                f"--overwrite to start again from step 0")
    if overwrite:
        import shutil

        for name in (result, *RUN_FILES):
            p = out / name
            if p.is_dir():
                shutil.rmtree(p)
            elif p.exists():
                p.unlink()
