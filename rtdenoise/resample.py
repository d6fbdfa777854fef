"""Reading images at continuous pixel coordinates, and warping a previous frame by motion vectors.

Shared by the network (rtdenoise.models.warp) and the TAA pass (rtdenoise.denoise.taa). Coordinates: continuous
pixel coordinates, pixel index i has its centre at i + 0.5; motion (format v1) is previous minus current position.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor


OFF_SCREEN = 1e4  # px: a motion this large leaves any image, so the pixel has no history


def finite_motion(motion: Tensor) -> Tensor:
    """Motion vectors made safe to warp with: clamped to +-``OFF_SCREEN`` px, and NaN / Inf sent off screen, so a
    pixel whose motion is unknown has no history (never the history of the pixel it sits on). The one rule of
    every stage that reads motion (the filters' reprojection and factors, TAA, the networks; docs/FORMAT.md)."""
    return torch.nan_to_num(motion, nan=OFF_SCREEN, posinf=OFF_SCREEN, neginf=-OFF_SCREEN).clamp(-OFF_SCREEN,
                                                                                                OFF_SCREEN)


def output_grid(out_size: tuple[int, int], like: Tensor) -> Tensor:
    """Output pixel centres (1, 2, Ho, Wo) in output pixels."""
    w, h = out_size
    ys = torch.arange(h, device=like.device, dtype=like.dtype) + 0.5
    xs = torch.arange(w, device=like.device, dtype=like.dtype) + 0.5
    return torch.stack([xs.view(1, -1).expand(h, w), ys.view(-1, 1).expand(h, w)], 0)[None]


def sample(img: Tensor, coords: Tensor, mode: str = "bilinear") -> Tensor:
    """Read ``img`` (B, C, H, W) at continuous pixel coordinates ``coords`` (B, 2, h, w); outside -> border value."""
    h, w = img.shape[-2:]
    gx = coords[:, 0] * (2.0 / w) - 1.0
    gy = coords[:, 1] * (2.0 / h) - 1.0
    return F.grid_sample(img, torch.stack([gx, gy], -1), mode=mode, padding_mode="border", align_corners=False)


def warp_previous_output(prev: Tensor, motion_out: Tensor, scale: float | Tensor, mode: str = "bilinear"
                         ) -> tuple[Tensor, Tensor]:
    """Warp the previous output (B, C, Ho, Wo; unjittered output grid) to the current frame.

    Output pixel q of frame t shows a surface whose previous projection is q + motion * scale (output pixels;
    ``scale`` a number or per-axis (1, 2, 1, 1)). Returns (warped (B, C, Ho, Wo), on-screen mask (B, 1, Ho, Wo)).
    """
    ho, wo = prev.shape[-2:]
    src = output_grid((wo, ho), prev) + motion_out * scale
    inside = ((src[:, 0:1] >= 0) & (src[:, 0:1] <= wo) & (src[:, 1:2] >= 0) & (src[:, 1:2] <= ho)).to(prev.dtype)
    return sample(prev, src, mode), inside
