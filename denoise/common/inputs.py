"""What the runner passes along with a frame (``frame.extras``, from sequence.json): output size, samples per pixel."""

from __future__ import annotations

import torch

from rtdenoise.frame import Frame


def output_size(frame: Frame) -> tuple[int, int] | None:
    """(W, H) the method must return: ``frame.extras['output_size']`` (set by the runner from sequence.json)."""
    s = frame.extras.get("output_size") if frame.extras else None
    if s is None:
        return None
    # 0-dim tensors while an ONNX trace records the size (input size x the graph's scale): kept, not frozen
    return tuple(v if isinstance(v, torch.Tensor) else int(v) for v in s[:2])


def samples_per_pixel(frame: Frame) -> float:
    """Samples per pixel of ``frame.color``: ``frame.extras['spp']`` (set by the runner from sequence.json), else 1."""
    s = frame.extras.get("spp") if frame.extras else None
    return 1.0 if s is None else float(s)
