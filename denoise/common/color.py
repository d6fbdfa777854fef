"""Colour maths shared by every method: luminance, YCoCg, radiance sanitising, lerp."""

from __future__ import annotations

import torch
from torch import Tensor

# Rec. 709 / sRGB primaries: the luminance SVGF (Falcor `luminance()`) and NRD use.
_LUMA = (0.2126, 0.7152, 0.0722)


def luminance(rgb: Tensor) -> Tensor:
    """Rec. 709 luminance of (B, 3, H, W) -> (B, 1, H, W)."""
    r, g, b = rgb[:, 0:1], rgb[:, 1:2], rgb[:, 2:3]
    return _LUMA[0] * r + _LUMA[1] * g + _LUMA[2] * b


def rgb_to_ycocg(rgb: Tensor) -> Tensor:
    """(B, 3, H, W) RGB -> YCoCg (the space NRD clamps history in: the box is tighter around luma)."""
    r, g, b = rgb[:, 0:1], rgb[:, 1:2], rgb[:, 2:3]
    return torch.cat([0.25 * r + 0.5 * g + 0.25 * b, 0.5 * r - 0.5 * b, -0.25 * r + 0.5 * g - 0.25 * b], 1)


def ycocg_to_rgb(ycc: Tensor) -> Tensor:
    y, co, cg = ycc[:, 0:1], ycc[:, 1:2], ycc[:, 2:3]
    t = y - cg
    return torch.cat([t + co, y + cg, t - co], 1)


def sanitize_radiance(x: Tensor, max_value: float) -> Tensor:
    """Make renderer radiance safe to filter: NaN -> 0, -Inf/negatives -> 0, +Inf and huge -> ``max_value``.

    NaN must never reach a history buffer (a NaN in a history stays there: the pixel is black forever), and one +Inf
    or 1e6 firefly must not overflow L^2 in the moments, so radiance is clamped to a finite ceiling.
    """
    x = torch.nan_to_num(x, nan=0.0, posinf=max_value, neginf=0.0)
    return x.clamp(0.0, max_value)


def lerp(a: Tensor, b: Tensor, t: Tensor | float) -> Tensor:
    """a + t (b - a), written out so every operand gets a gradient (torch.lerp needs equal dtypes/shapes)."""
    return a + t * (b - a)
