"""A run's training curves as one PNG: the training loss (and its running mean) and the mean PSNR of every scored
split (``val/mean``, ``test/mean`` in ``log.jsonl``) against the step. Written by ``train`` after every scoring and at
the end (``RUN/curves.png``)."""

from __future__ import annotations

import json
import os
from pathlib import Path


def read_log(path: Path) -> list[dict]:
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]


def running_mean(values: list[float], window: int) -> list[float]:
    out, acc = [], 0.0
    for i, v in enumerate(values):
        acc += v - (values[i - window] if i >= window else 0.0)
        out.append(acc / min(i + 1, window))
    return out


def _series(run: Path) -> tuple[list[dict], dict[str, list[tuple[int, float]]]]:
    recs = read_log(Path(run) / "log.jsonl")
    # a resumed run appends the steps after its checkpoint again: the last record of a step is the one that holds
    train = sorted({r["step"]: r for r in recs if "kind" not in r and "loss" in r}.values(), key=lambda r: r["step"])
    splits = {split: sorted({r["step"]: r["psnr"] for r in recs
                             if r.get("kind") == f"{split}/mean" and "psnr" in r}.items()) for split in ("val", "test")}
    return train, splits


def plot_run(run: Path, png: Path | None = None, earlier: tuple[Path, ...] = ()) -> Path:
    """Draw ``run``'s curves into ``png`` (default ``RUN/curves.png``); ``earlier``: the runs (phases) it
    continues, drawn first, each one's steps after the one before (dotted lines mark where a phase starts)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run = Path(run)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    steps, loss, pts, offset = [], [], {"val": [], "test": []}, 0
    for phase in (*earlier, run):
        train, splits = _series(phase)
        steps += [offset + r["step"] for r in train]
        loss += [r["loss"] for r in train]
        for k, v in splits.items():
            pts[k] += [(offset + st, p) for st, p in v]
        if offset:
            for ax in (a, b):
                ax.axvline(offset, color="0.6", ls=":", lw=1)
        offset += train[-1]["step"] if train else 0
    if loss:
        a.plot(steps, loss, color="0.75", lw=0.8, label="loss (logged steps)")
        a.plot(steps, running_mean(loss, 20), color="C0", lw=1.5, label="running mean (20 logs)")
        a.set_yscale("log")
    a.set_xlabel("step")
    a.set_title("training loss")
    a.legend(fontsize=8)
    for i, split in enumerate(("val", "test")):
        if pts[split]:
            b.plot(*zip(*pts[split]), marker="o", color=f"C{i + 1}", label=f"{split} mean PSNR")
    b.set_xlabel("step")
    b.set_ylabel("dB")
    b.set_title("scored splits (never trained on)")
    if b.lines:
        b.legend(fontsize=8)
    fig.suptitle(" -> ".join(Path(p).name for p in (*earlier, run)))
    fig.tight_layout()
    png = Path(png) if png else Path(run) / "curves.png"
    tmp = png.with_name(png.name + ".tmp.png")  # matplotlib picks the format from the suffix
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, png)
    return png
