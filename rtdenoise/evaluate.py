"""``rtdenoise eval OUT --reference SEQ``: score a denoiser output folder against a sequence's references.

Writes ``OUT/metrics.json`` (per frame and mean) and ``OUT/metrics.csv`` (one row per frame) and prints the means.
``energy`` is mean output / mean reference (linear HDR; per frame, and over the whole sequence as the ratio of the
sums): 1 keeps the reference's brightness, below 1 loses light.

Two region scores of the whole sequence (from the input G-buffers; absent when the sequence lacks the channels):
``halo_db`` = 10 log10 of the mean squared error within 3 px of an emitter's edge over that of the pixels farther
from every emitter (NaN without emitters; above 1 dB: a halo or dark ring around lights), and ``edge_hue`` = the
mean chromaticity error of pixels at depth / object-id discontinuities over that of the rest (above 1: coloured
outlines).
"""

from __future__ import annotations

import argparse
import csv
import io
import math
from pathlib import Path
from typing import Iterable

import torch
from tqdm import tqdm

from .metrics import (METRICS, chroma_error, emitter_edge_masks, frame_metrics, geometry_edge_mask, region_sums,
                      squared_error)
from .atomic import write_json_atomic, write_text_atomic
from .errors import FormatError
from .output import read_output, read_run
from .sequence import Sequence


HALO_RADIUS = 3  # output pixels either side of an emitter's edge


class RegionScores:
    """Accumulates the region sums of ``halo_db`` and ``edge_hue`` over a sequence's frames."""

    def __init__(self, seq: Sequence):
        self.seq = seq
        self.channels = [c for c in ("emission", "depth", "object_id") if seq.has(c)]
        self.sums = {"halo": [0.0] * 4, "hue": [0.0] * 4}

    @property
    def active(self) -> bool:
        return "depth" in self.channels or "emission" in self.channels

    def add(self, i: int, out: torch.Tensor, ref: torch.Tensor) -> None:
        f = self.seq.frame(i, self.channels)
        size = tuple(ref.shape[-2:])
        if f.emission is not None:
            band, rest = emitter_edge_masks(f.emission, size, HALO_RADIUS)
            self._add("halo", region_sums(squared_error(out, ref), band, rest))
        if f.depth is not None:
            edges = geometry_edge_mask(f.depth, size, f.object_id)
            self._add("hue", region_sums(chroma_error(out, ref), edges, ~edges))

    def _add(self, key: str, sums) -> None:
        self.sums[key] = [a + b for a, b in zip(self.sums[key], sums)]

    def means(self) -> dict[str, float]:
        res = {}
        for key, name in (("halo", "halo_db"), ("hue", "edge_hue")):
            si, ni, so, no = self.sums[key]
            if ni > 0 and no > 0 and so > 0:
                ratio = (si / ni) / (so / no)
                res[name] = float(10 * math.log10(max(ratio, 1e-12))) if key == "halo" else float(ratio)
            elif key == "halo" and "emission" in self.channels:
                res[name] = float("nan")
        return res


def evaluate_frames(outputs: Iterable[torch.Tensor], seq: Sequence, with_flip: bool = True, progress: bool = False,
                    flip_every: int = 1, regions: bool = True) -> dict:
    """Metrics of a stream of outputs (1, 3, H, W) at output_size against ``seq``'s references, frame by frame.

    HDR-FLIP costs ~1 s per 96x96 frame on 2 cores; ``flip_every`` = k scores it on every k-th frame only (its mean
    is then over those frames, the other metrics over all).
    """
    per_frame = []
    prev = None
    scores = RegionScores(seq) if regions else None
    it = enumerate(outputs)
    for i, out in tqdm(it, total=len(seq), desc="eval", disable=not progress, leave=False):
        ref = seq.reference(i).color
        if out.shape[-2:] != ref.shape[-2:]:
            raise ValueError(f"output frame {i} is {tuple(out.shape[-2:])} (H, W), reference is {tuple(ref.shape[-2:])}")
        m = frame_metrics(out, ref, prev, with_flip=with_flip and i % flip_every == 0)
        m["frame"] = i
        per_frame.append(m)
        if scores is not None and scores.active:
            scores.add(i, out, ref)
        prev = (out, ref)
    keys = [k for k in METRICS if k in per_frame[0]]
    mean = {k: float(torch.tensor([f[k] for f in per_frame if k in f], dtype=torch.float64).mean()) for k in keys}
    if len(per_frame) > 1:  # frame 0 has no temporal term
        mean["temporal"] = float(sum(f["temporal"] for f in per_frame[1:]) / (len(per_frame) - 1))
    # energy of the sequence: its mean output over its mean reference (a dark frame does not dominate, as it would
    # in a mean of per-frame ratios)
    total_ref = sum(f["mean_reference"] for f in per_frame)
    mean["energy"] = sum(f["mean_output"] for f in per_frame) / total_ref if total_ref > 0 else float("nan")
    if scores is not None and scores.active:
        mean.update(scores.means())
    return {"sequence": str(seq.path), "frames": len(per_frame), "mean": mean, "per_frame": per_frame}


def write_metrics(out_dir: Path, result: dict) -> None:
    write_json_atomic(out_dir / "metrics.json", result)
    keys = ["frame"] + list(result["mean"])
    text = io.StringIO(newline="")
    w = csv.DictWriter(text, fieldnames=keys, extrasaction="ignore")
    w.writeheader()
    for row in result["per_frame"]:
        w.writerow(row)
    write_text_atomic(out_dir / "metrics.csv", text.getvalue())


def check_output_folder(out_dir: Path, seq: Sequence) -> None:
    """A whole denoiser output of ``seq``: ``run.json`` present (written last, so its absence means an interrupted
    or foreign folder) and exactly the frames 0..N-1 of the reference sequence, no more and no fewer."""
    if not out_dir.is_dir():
        raise FileNotFoundError(f"{out_dir}: no such output folder")
    if not (out_dir / "run.json").is_file():
        raise FormatError(f"{out_dir}: no run.json, so not a finished `rtdenoise denoise` output (interrupted, or "
                          f"written by something else); denoise it again")
    on_disk = sorted(int(p.stem) for p in out_dir.glob("[0-9][0-9][0-9][0-9].exr"))
    if on_disk != list(range(len(seq))):
        have = f"{len(on_disk)} frames ({on_disk[0]:04d}..{on_disk[-1]:04d}.exr)" if on_disk else "no frames"
        raise FormatError(f"{out_dir}: holds {have}, the reference sequence {seq.path} has {len(seq)} "
                          f"(0000..{len(seq) - 1:04d}.exr); an output of another sequence or run?")
    frames = read_run(out_dir).get("frames")
    if frames is not None and frames != len(seq):
        raise FormatError(f"{out_dir / 'run.json'}: frames is {frames}, the reference sequence {seq.path} has {len(seq)}")


def evaluate_output(out_dir: str | Path, seq_dir: str | Path, with_flip: bool = True, progress: bool = False) -> dict:
    seq = Sequence(seq_dir)
    out_dir = Path(out_dir)
    check_output_folder(out_dir, seq)
    outputs = (read_output(out_dir, i, size=seq.meta.output_size) for i in range(len(seq)))
    result = evaluate_frames(outputs, seq, with_flip=with_flip, progress=progress)
    result["output"] = str(out_dir)
    write_metrics(out_dir, result)
    return result


def format_means(name: str, mean: dict) -> str:
    return f"{name:<28s} " + "  ".join(f"{k} {v:.4f}" for k, v in mean.items())


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("output", type=Path, help="denoiser output folder (NNNN.exr with color at output_size)")
    p.add_argument("--reference", type=Path, required=True, help="the sequence folder whose reference/ frames to compare with")
    p.add_argument("--no-flip", action="store_true", help="skip HDR-FLIP (the slowest metric)")


def run(args: argparse.Namespace) -> int:
    result = evaluate_output(args.output, args.reference, with_flip=not args.no_flip, progress=True)
    print(format_means(str(args.output), result["mean"]))
    print(f"per-frame metrics: {args.output / 'metrics.json'}, {args.output / 'metrics.csv'}")
    return 0
