"""Analytic motion vectors (format v1): previous unjittered projection minus this frame's unjittered projection.

A surface point p of object k at frame t was at p_prev = M_k(t-1) M_k(t)^-1 p (rigid transforms from the scene,
not from the image); it is projected with frame t-1's camera without jitter. This frame's unjittered projection of
p is where its primary ray went: pixel_centre + jitter. Background pixels are points at infinity along the ray
direction, so only the camera's rotation moves them.

A point behind the previous camera (view z <= 0 in frame t-1: a fast turn, a camera cut) has no previous
projection; the perspective division would mirror it onto the screen. Its motion is ``off_screen_motion(size)``
= (-2 W, -2 H) input pixels, so pixel + motion lies a whole frame outside the image from every pixel and any
reprojection rejects it. The same holds for a background direction behind the previous camera.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
import torch

from rtdenoise.camera import project

from .gbuffer import CameraState, GBuffer, pixel_grid


def off_screen_motion(size: tuple[int, int]) -> tuple[float, float]:
    """The motion of a point that has no previous projection: (-2 W, -2 H), off-screen from every pixel."""
    return -2.0 * size[0], -2.0 * size[1]


def project_direction(d: np.ndarray, cam: CameraState, size: tuple[int, int]) -> np.ndarray:
    """Pixel (2, N) of the point at infinity along world directions d (3, N); NaN behind the camera."""
    w, h = size
    c = cam.to_world[:3, :3].T @ d
    k = 1.0 / (2.0 * math.tan(math.radians(cam.fov_x) / 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        u = 0.5 - c[0] / c[2] * k
        v = 0.5 - c[1] / c[2] * k * (w / h)
    out = np.stack([u * w, v * h])
    out[:, c[2] <= 1e-9] = np.nan
    return out


def project_points(p: np.ndarray, cam: CameraState, size: tuple[int, int]) -> np.ndarray:
    """Pixel (2, N) of world points p (3, N) with the shared projection of rtdenoise.camera (float64); NaN for
    points behind the camera (view z <= 0)."""
    pts = torch.from_numpy(np.ascontiguousarray(p, dtype=np.float64)).view(1, 3, 1, -1)
    px, z = project(pts, torch.from_numpy(cam.to_world)[None], torch.tensor([cam.fov_x], dtype=torch.float64), size)
    out = px.view(2, -1).numpy().copy()
    out[:, z.view(-1).numpy() <= 0] = np.nan
    return out


def motion_vectors(g: GBuffer, cam_prev: CameraState, size: tuple[int, int], jitter: tuple[float, float],
                   relative: Callable[[int], np.ndarray]) -> np.ndarray:
    """Motion (2, N) in input pixels.

    ``relative(object_id)`` is M(t-1) M(t)^-1 of that object.
    """
    xs, ys = pixel_grid(size, jitter)
    here = np.stack([xs, ys])
    prev = project_direction(g.direction, cam_prev, size)
    p = g.position.astype(np.float64)
    for oid in np.unique(g.object_id[g.valid]):
        sel = g.valid & (g.object_id == oid)
        m = relative(int(oid))
        p_prev = m[:3, :3] @ p[:, sel] + m[:3, 3:4]
        prev[:, sel] = project_points(p_prev, cam_prev, size)
    motion = prev - here
    # behind the previous camera (NaN from either projection): no previous position on screen, no history to fetch
    behind = ~np.isfinite(motion).all(0)
    motion[:, behind] = np.array(off_screen_motion(size))[:, None]
    return motion.astype(np.float32)
