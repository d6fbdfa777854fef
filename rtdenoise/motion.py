"""Following a format-v1 ``motion`` channel back to the previous frame (numpy, for scoring and tests)."""

from __future__ import annotations

import numpy as np


def previous_pixel(motion: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(px, py, inside): for each pixel of ``motion`` (2, H, W) the nearest pixel of the previous frame its surface
    point came from (pixel + motion, rounded; clipped into the frame) and whether that lies inside the frame
    (docs/FORMAT.md: motion is the previous projection minus this one, in input pixels)."""
    h, w = motion.shape[-2:]
    ys, xs = np.mgrid[0:h, 0:w]
    px, py = np.rint(xs + motion[0]).astype(int), np.rint(ys + motion[1]).astype(int)
    inside = (px >= 0) & (px < w) & (py >= 0) & (py < h)
    return px.clip(0, w - 1), py.clip(0, h - 1), inside
