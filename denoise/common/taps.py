"""Shifted views: how every filter here visits its taps.

A filter over K taps is a Python loop over the K tap offsets, each a strided view of the whole (padded) image,
never a loop over pixels. Out-of-image taps read zeros; callers multiply by a padded validity mask so those
taps get weight 0 (no reflect/replicate padding, which would double-count border pixels).
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor


class Padded:
    """Zero-padded copy of ``x`` (B, C, H, W) from which :meth:`tap` returns the view shifted by (dx, dy).

    ``tap(dx, dy)[..., y, x] == x[..., y + dy, x + dx]`` inside the image, 0 outside. One pad per filter level.
    """

    def __init__(self, x: Tensor, radius: int):
        self.r = int(radius)
        self.h, self.w = x.shape[-2:]
        self.x = F.pad(x, (self.r, self.r, self.r, self.r)) if self.r > 0 else x

    def tap(self, dx: int, dy: int) -> Tensor:
        r = self.r
        return self.x[..., r + dy: r + dy + self.h, r + dx: r + dx + self.w]


def shift(x: Tensor, dx: int, dy: int) -> Tensor:
    """One shifted view (zeros outside); for many taps of the same tensor use :class:`Padded`."""
    return Padded(x, max(abs(dx), abs(dy))).tap(dx, dy)


def box_sum(x: Tensor, radius: int) -> Tensor:
    """Sum over the (2r+1)^2 box (zeros outside), separable: 2 (2r+1) shifted adds instead of (2r+1)^2.

    (avg_pool2d was measured 100x slower than this on small CPU tensors.)"""
    p = Padded(x, radius)
    rows = sum(p.x[..., :, radius + i: radius + i + p.w] for i in range(-radius, radius + 1))
    return sum(rows[..., radius + j: radius + j + p.h, :] for j in range(-radius, radius + 1))


def window_mean(x: Tensor, radius: int) -> Tensor:
    """Mean of ``x`` (B, C, H, W) over the (2 radius + 1)^2 window around each pixel, inside the image: two
    separable average pools (ONNX AveragePool). For the wide windows of the energy rescales (radius 16-32), where
    :func:`box_sum`'s 2 (2r+1) shifted adds would be as many graph nodes."""
    k = 2 * radius + 1
    x = F.avg_pool2d(x, (1, k), 1, (0, radius), count_include_pad=False)
    return F.avg_pool2d(x, (k, 1), 1, (radius, 0), count_include_pad=False)


def box_mean(x: Tensor, radius: int, weight: Tensor) -> Tensor:
    """Weighted (2r+1)^2 box mean sum(w x) / sum(w) over valid taps (``weight`` (B, 1, H, W), 0 = skip)."""
    return box_sum(x * weight, radius) / box_sum(weight, radius).clamp_min(1e-8)


def box_clamp(value: Tensor, ref: Tensor, radius: int, sigma_scale, weight: Tensor) -> Tensor:
    """Clamp ``value`` into mean +- sigma_scale * std of ``ref`` over the (2r+1)^2 box (``weight``: valid taps),
    per channel; the box always holds ``ref`` itself, so a pixel on an edge (outside its neighbourhood's
    mean +- k sigma) is not pulled towards its neighbours when value == ref. TAA and the supersampled factors use
    it; ReLAX's history clamp builds the same box itself (its antilag also needs the sigma)."""
    lo, hi = box_bounds(ref, radius, sigma_scale, weight)
    return torch.minimum(torch.maximum(value, lo), hi)


def box_bounds(ref: Tensor, radius: int, sigma_scale, weight: Tensor) -> tuple[Tensor, Tensor]:
    """The box of :func:`box_clamp`: (lo, hi) = mean -+ sigma_scale * std of ``ref``, widened to hold ``ref``."""
    m1 = box_mean(ref, radius, weight)
    m2 = box_mean(ref * ref, radius, weight)
    sigma = torch.sqrt((m2 - m1 * m1).clamp_min(0) + 1e-12)
    return torch.minimum(m1 - sigma_scale * sigma, ref), torch.maximum(m1 + sigma_scale * sigma, ref)
