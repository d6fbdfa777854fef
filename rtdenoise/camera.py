"""Camera conventions of format v1 and the projection every stage shares.

Mitsuba's convention: camera space has +z forward, +x to the viewer's left, +y up; image u grows to the right,
v grows downwards. For a world point p with c = inverse(to_world) p:

    u = 0.5 - (c.x / c.z) / (2 tan(fov_x / 2))
    v = 0.5 - (c.y / c.z) * (W / H) / (2 tan(fov_x / 2))
    pixel = (u W, v H)        # continuous: pixel index i has its centre at i + 0.5

Jitter: frame t's primary ray of pixel (i, j) goes through (i + 0.5 + jx, j + 0.5 + jy); jx, jy in [-0.5, 0.5]
from the Halton(2, 3) sequence (index t + 1, minus 0.5), as temporal upscalers use.
"""

from __future__ import annotations

import math

import torch
from torch import Tensor

from .resample import OFF_SCREEN


def radical_inverse(index: int, base: int) -> float:
    """Van der Corput radical inverse of ``index`` in ``base`` (index >= 1 gives values in (0, 1))."""
    f, r = 1.0, 0.0
    while index > 0:
        f /= base
        r += f * (index % base)
        index //= base
    return r


def halton_jitter(frame: int, period: int = 0) -> tuple[float, float]:
    """Sub-pixel jitter of a frame in [-0.5, 0.5): Halton(2, 3) at index frame + 1 (optionally cycling)."""
    i = (frame % period if period else frame) + 1
    return radical_inverse(i, 2) - 0.5, radical_inverse(i, 3) - 0.5


def focal_scale(fov_x_deg: Tensor | float) -> Tensor:
    """1 / (2 tan(fov_x / 2)): maps x/z in camera space to a fraction of the image width."""
    # a tensor is cast, not wrapped: torch.as_tensor would be a constant in a traced (ONNX) graph
    fov = fov_x_deg.to(torch.float64) if isinstance(fov_x_deg, Tensor) else torch.tensor(fov_x_deg, dtype=torch.float64)
    return 1.0 / (2.0 * torch.tan(torch.deg2rad(fov) / 2.0))


def world_to_camera(points: Tensor, to_world: Tensor) -> Tensor:
    """Transform world points (B, 3, H, W) to camera space with the inverse of ``to_world`` (B, 4, 4)."""
    inv = torch.linalg.inv(to_world.to(torch.float64)).to(points.dtype)
    rot, trans = inv[:, :3, :3], inv[:, :3, 3]
    return torch.einsum("bij,bjhw->bihw", rot, points) + trans[:, :, None, None]


def project(points: Tensor, to_world: Tensor, fov_x: Tensor, size: tuple[int, int]) -> tuple[Tensor, Tensor]:
    """Project world points to continuous pixel coordinates (unjittered).

    Args:
        points: world positions (B, 3, H, W).
        to_world: camera-to-world matrices (B, 4, 4), Mitsuba convention.
        fov_x: horizontal field of view in degrees (B,).
        size: image (W, H) in pixels of the target frame.

    Returns:
        (pixel (B, 2, H, W) with x right, y down, in pixels; view z (B, 1, H, W)). A point on or behind the camera
        plane (z <= 0) has no projection (the division would mirror it onto the image): its pixel is
        (-OFF_SCREEN, -OFF_SCREEN), outside any image, so a reprojection through it finds no history.
    """
    w, h = size
    c = world_to_camera(points, to_world)
    z = c[:, 2:3]
    k = focal_scale(fov_x).to(points.dtype).view(-1, 1, 1, 1)
    ahead = z > 1e-12
    safe_z = torch.where(ahead, z, torch.ones_like(z))
    u = 0.5 - (c[:, 0:1] / safe_z) * k
    v = 0.5 - (c[:, 1:2] / safe_z) * k * (w / h)
    pixel = torch.cat([u * w, v * h], 1)
    return torch.where(ahead, pixel, torch.full_like(pixel, -OFF_SCREEN)), z


def pixel_centres(size: tuple[int, int], jitter: Tensor | None = None, dtype=torch.float32) -> Tensor:
    """Continuous coordinates (1 or B, 2, H, W) of each pixel's sample: index + 0.5 (+ jitter (B, 2))."""
    w, h = size
    ys, xs = torch.meshgrid(torch.arange(h, dtype=dtype) + 0.5, torch.arange(w, dtype=dtype) + 0.5, indexing="ij")
    grid = torch.stack([xs, ys], 0)[None]
    if jitter is not None:
        grid = grid + jitter.to(dtype).view(-1, 2, 1, 1)
    return grid


def look_at(origin, target, up) -> list[list[float]]:
    """Mitsuba's look_at as a 4x4 row-major camera-to-world matrix (+z forward, +x left, +y up)."""
    o, t, u = (torch.as_tensor(v, dtype=torch.float64) for v in (origin, target, up))
    d = t - o
    d = d / d.norm()
    left = torch.linalg.cross(u, d)
    left = left / left.norm()
    new_up = torch.linalg.cross(d, left)
    m = torch.eye(4, dtype=torch.float64)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = left, new_up, d, o
    return m.tolist()


def fov_y_deg(fov_x_deg: float, size: tuple[int, int]) -> float:
    w, h = size
    return math.degrees(2 * math.atan(math.tan(math.radians(fov_x_deg) / 2) * h / w))
