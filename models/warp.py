"""Resampling between the input grid and the output grid: motion warping and jitter-aware sample placement.

Coordinates: continuous pixel coordinates, pixel index i has its centre at i + 0.5. An input sample (i, j) of frame
t lies at (i + 0.5 + jitter_x, j + 0.5 + jitter_y) input pixels = that times ``scale`` output pixels.
Motion (format v1) is in input pixels: previous projection minus current projection.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor

from rtdenoise.resample import finite_motion, output_grid, sample, warp_previous_output  # noqa: F401  (re-exported)


def motion_at_output(motion: Tensor, jitter: Tensor, scale: float, out_size: tuple[int, int]) -> Tensor:
    """Motion (B, 2, Ho, Wo) in input pixels at each output pixel centre.

    The input's motion samples sit at index + 0.5 + jitter, so the output centre q reads the motion field at
    input index coordinate q / scale - jitter (bilinear).
    """
    q = output_grid(out_size, motion) / scale - jitter.to(motion.dtype).view(-1, 2, 1, 1)
    return sample(motion, q)


def jitter_splat(x: Tensor, jitter: Tensor, scale: float, out_size: tuple[int, int]) -> tuple[Tensor, Tensor]:
    """Place each input sample at its jittered position in the output grid (nearest output pixel).

    For an output pixel q the candidate input sample is i = round(q / scale - 0.5 - jitter); it lands on q when
    its position (i + 0.5 + jitter) * scale falls inside q's pixel. With scale >= 1 each output pixel receives at
    most one sample; the others get 0 and mask 0. Accumulating over jittered frames fills the output grid.
    This is a gather, not a scatter, so it exports to ONNX and runs at any size.

    Returns (splat (B, C, Ho, Wo), mask (B, 1, Ho, Wo)).
    """
    b, c, h, w = x.shape
    wo, ho = out_size
    j = jitter.to(x.dtype).view(-1, 2, 1, 1)
    q = output_grid(out_size, x)
    idx = torch.floor(q / scale - j)  # index whose sample (idx + 0.5 + j) is nearest to q / scale
    pos = (idx + 0.5 + j) * scale  # that sample's position in output pixels
    qpix = torch.floor(q)
    lands = (torch.floor(pos) == qpix).all(1, keepdim=True)
    ix = idx[:, 0].clamp(0, w - 1).long()
    iy = idx[:, 1].clamp(0, h - 1).long()
    inside = ((idx[:, 0:1] >= 0) & (idx[:, 0:1] < w) & (idx[:, 1:2] >= 0) & (idx[:, 1:2] < h))
    flat = (iy * w + ix).view(b, 1, ho * wo).expand(b, c, ho * wo)
    gathered = torch.gather(x.reshape(b, c, h * w), 2, flat).view(b, c, ho, wo)
    mask = (lands & inside).to(x.dtype)
    return gathered * mask, mask


def upsample_to(x: Tensor, out_size: tuple[int, int], mode: str = "bilinear") -> Tensor:
    """Resize to (W, H). No same-size shortcut: bilinear at equal size is an exact identity, and a branch on the
    size would be frozen into an exported graph."""
    w, h = out_size
    return F.interpolate(x, size=(h, w), mode=mode, align_corners=False)
