"""ReLAX pass 4 (NRD history clamping): clamp the slow history into the fast history's 5x5 YCoCg box."""

from __future__ import annotations

import torch
from torch import Tensor

from ..common.color import rgb_to_ycocg, ycocg_to_rgb
from ..common.taps import box_clamp
from .pack import fast, history, moments, pack, slow


def history_clamp(packed: Tensor, hit: Tensor, sigma_scale: Tensor) -> Tensor:
    """slow' = clamp(slow, mean - k sigma, mean + k sigma) of the fast history over 5x5 (YCoCg), k = 2 (NRD).

    The fast history (6 frames) reacts quickly to change; bounding the slow one (30 frames) by it cuts ghosting
    and lag while keeping the slow one's low noise where nothing changes.
    """
    # the box always contains the pixel's own fast value: a pixel on an edge lies outside its neighbourhood's
    # mean +- 2 sigma and would otherwise be clamped even with no history at all (frame 0, slow == fast)
    clamped = box_clamp(rgb_to_ycocg(slow(packed)), rgb_to_ycocg(fast(packed)), 2, sigma_scale, hit)
    rgb = ycocg_to_rgb(clamped).clamp_min(0)
    rgb = torch.where(hit > 0, rgb, slow(packed))
    return pack(rgb, fast(packed), moments(packed), history(packed))
