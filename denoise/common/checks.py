"""Shape checks at the edge of every public ``step()`` (kornia style): the message names the channel and the
shape it needed. The insides trust the types; the branch-free form skips them (a graph's inputs have declared
shapes, and a trace would freeze the comparisons)."""

from __future__ import annotations

from torch import Tensor

from rtdenoise.channels import CHANNELS
from rtdenoise.frame import Frame


def check_frame(frame: Frame, where: str, *required: str) -> None:
    """Every loaded buffer of ``frame`` is (B, C, H, W) with its registry channel count C and ``color``'s B, H,
    W; ``jitter`` is (B, 2); ``required`` channels are loaded. Raises ValueError (shape) or KeyError (missing)."""
    frame.require("color", *required)
    color = frame.color
    if not isinstance(color, Tensor) or color.dim() != 4 or color.shape[1] != 3:
        raise ValueError(f"{where}: frame.color must be (B, 3, H, W), got {tuple(getattr(color, 'shape', ()))}")
    b, _, h, w = color.shape
    for name, spec in CHANNELS.items():
        t = getattr(frame, name, None)
        if t is None:
            continue
        want = (b, len(spec.components), h, w)
        if tuple(t.shape) != want:
            raise ValueError(f"{where}: frame.{name} must be (B, {want[1]}, H, W) = {want} like color, "
                             f"got {tuple(t.shape)}")
    if frame.jitter is not None and tuple(frame.jitter.shape) != (b, 2):
        raise ValueError(f"{where}: frame.jitter must be (B, 2) = {(b, 2)}, got {tuple(frame.jitter.shape)}")
