"""Precision policy: 16-bit frames are filtered in float32 and the history is stored in the frame's dtype.

CPU/GPU kernels for half are not uniformly available or accurate, so the maths runs in float32 (float64 stays
float64, for gradcheck); the state is cast back to the input dtype, clamped to its finite range, so a 16-bit
pipeline holds 16-bit history and Inf cannot be stored. The luminance moments (L, L^2) are stored as (L, sqrt L^2)
(:func:`encode_moments`): L^2 overflows fp16 above L = 256, and a clamped L^2 gave a zero variance, which left
those pixels unfiltered; its square root has the range of L.
"""

from __future__ import annotations

import torch
from torch import Tensor


def compute_dtype(dtype: torch.dtype) -> torch.dtype:
    return torch.float64 if dtype == torch.float64 else torch.float32


def storer(dtype: torch.dtype):
    """Function that casts a tensor to the storage dtype, clamped to that dtype's finite range."""
    big = torch.finfo(dtype).max

    def store(t: Tensor) -> Tensor:
        if dtype in (torch.float16, torch.bfloat16):
            t = t.clamp(-big, big)
        return t.to(dtype)

    return store


def load(t: Tensor | None, dtype: torch.dtype) -> Tensor | None:
    return None if t is None else t.to(dtype)


def encode_moments(moments: Tensor) -> Tensor:
    """(B, 2, H, W) luminance moments (L, L^2) -> their stored form (L, sqrt L^2) (module docstring)."""
    # the clamp keeps sqrt's gradient finite at 0; decode's square brings the product back to 1
    return torch.cat([moments[:, :1], moments[:, 1:2].clamp_min(1e-20).sqrt()], 1)


def decode_moments(stored: Tensor) -> Tensor:
    """The stored form (L, sqrt L^2) -> (L, L^2)."""
    return torch.cat([stored[:, :1], stored[:, 1:2].square()], 1)
