"""ReLAX's per-signal history, packed (B, 9, H, W) as NRD keeps it: slow colour, fast colour, luminance moments,
history length. The slices name the channels; :func:`pack` builds one."""

from __future__ import annotations

import torch
from torch import Tensor

from ..common.precision import decode_moments, encode_moments

SLOW = slice(0, 3)  # slow history colour (demodulated, linear), capped at max_accumulated_frames_*
FAST = slice(3, 6)  # fast history colour, capped at fast_history_frames (the clamp box's source)
MOMENTS = slice(6, 8)  # (L, L^2) of the luminance, at the fast rate; (L, sqrt L^2) in the state (:func:`stored`)
HISTORY = slice(8, 9)  # history length h in frames
COLOURS_AND_MOMENTS = slice(0, 8)  # what the history fix blurs (NRD's IlluminationAnd2ndMoment)
CHANNELS = 9


def slow(p: Tensor) -> Tensor:
    return p[:, SLOW]


def fast(p: Tensor) -> Tensor:
    return p[:, FAST]


def moments(p: Tensor) -> Tensor:
    return p[:, MOMENTS]


def history(p: Tensor) -> Tensor:
    return p[:, HISTORY]


def pack(slow_colour: Tensor, fast_colour: Tensor, luminance_moments: Tensor, history_length: Tensor) -> Tensor:
    return torch.cat([slow_colour, fast_colour, luminance_moments, history_length], 1)


def stored(p: Tensor) -> Tensor:
    """The pack as the state holds it: the moments as (L, sqrt L^2) (denoise/common/precision.py)."""
    return torch.cat([p[:, :MOMENTS.start], encode_moments(p[:, MOMENTS]), p[:, MOMENTS.stop:]], 1)


def loaded(p: Tensor) -> Tensor:
    """A state's pack back in the form the passes use (the inverse of :func:`stored`)."""
    return torch.cat([p[:, :MOMENTS.start], decode_moments(p[:, MOMENTS]), p[:, MOMENTS.stop:]], 1)
