"""Small inputs for tests and timing: crops of real frames and a synthetic frame of any size.

The synthetic frame is a camera looking at a tilted textured plane with a bump, shaded by one noisy light
term: every channel a method reads, at any resolution, with no renderer. It is for timing and memory only; the
behavioural tests run on the conformance renders (real inputs).
"""

from __future__ import annotations

import dataclasses
import math

import torch

from rtdenoise.camera import focal_scale, halton_jitter, look_at, pixel_centres
from rtdenoise.channels import CHANNELS
from rtdenoise.frame import Camera, Frame


def crop(frame: Frame, x: int, y: int, w: int, h: int) -> Frame:
    """The (w, h) window at (x, y) of every loaded channel (camera/jitter kept: projection uses the window's
    own pixel grid, so motion stays consistent only for methods that do not re-project positions; tests that
    need cameras use whole frames)."""
    return dataclasses.replace(frame, **{n: t[..., y:y + h, x:x + w].clone() for n, t in frame.items()},
                               extras=dict(frame.extras))


def without_camera(frame: Frame) -> Frame:
    return dataclasses.replace(frame, camera=None, extras=dict(frame.extras))


def synthetic_frame(width: int, height: int, index: int = 0, seed: int = 0, dtype=torch.float32,
                    specular: bool = True, emission: bool = True) -> Frame:
    """A plausible frame (B=1) of a static camera over a plane with a bump; colour is 1-spp-like noisy."""
    g = torch.Generator().manual_seed(seed * 100003 + index)
    ys, xs = torch.meshgrid(torch.linspace(-1, 1, height), torch.linspace(-1, 1, width), indexing="ij")
    bump = torch.exp(-((xs - 0.2) ** 2 + (ys + 0.1) ** 2) / 0.08)
    depth = (3.0 + 1.5 * ys + 0.6 * bump)[None, None]
    nx, ny = -0.6 * (xs - 0.2) * bump, 0.5 - 0.6 * (ys + 0.1) * bump
    n = torch.stack([nx, ny, -torch.ones_like(xs)], 0)
    n = (n / n.norm(dim=0, keepdim=True))[None]
    checker = ((torch.floor(xs * 8) + torch.floor(ys * 8)) % 2)[None, None]
    albedo = torch.cat([0.2 + 0.6 * checker, 0.3 + 0.3 * checker, 0.5 - 0.2 * checker], 1)
    light = (0.5 + 0.5 * (n[:, 1:2]).clamp_min(0))
    noise = torch.rand(1, 3, height, width, generator=g)
    diffuse = albedo * light * (-torch.log(noise.clamp_min(1e-4))) ** 1.5 / math.gamma(2.5)
    spec = 0.2 * bump[None, None] * torch.rand(1, 3, height, width, generator=g) * 2 if specular else None
    emis = torch.zeros(1, 3, height, width) if emission else None
    color = diffuse + (spec if spec is not None else 0)
    cam = Camera(torch.tensor([look_at([0, 0, -3], [0, 0, 0], [0, 1, 0])], dtype=torch.float64),
                 torch.tensor([50.0], dtype=torch.float64), torch.tensor([0.01], dtype=torch.float64),
                 torch.tensor([1000.0], dtype=torch.float64))
    jitter = torch.tensor([halton_jitter(index)], dtype=torch.float32)
    pos = _positions(depth, cam, jitter)
    f = Frame(color=color, albedo=albedo, specular_albedo=torch.full_like(albedo, 0.04), normal=n, depth=depth,
              position=pos, motion=torch.zeros(1, 2, height, width), roughness=0.3 + 0.5 * checker,
              emission=emis, diffuse=diffuse, specular=spec,
              diffuse_hitdist=torch.full_like(depth, 1.0), specular_hitdist=torch.full_like(depth, 2.0) if specular
              else None, object_id=torch.ones_like(depth),
              reshade=color * (1 + 0.05 * torch.rand(1, 3, height, width, generator=g)),
              camera=cam, jitter=jitter, index=index)
    return f.map(lambda t: t.to(dtype)) if dtype != torch.float32 else f


def _positions(depth: torch.Tensor, cam: Camera, jitter: torch.Tensor) -> torch.Tensor:
    """World positions (1, 3, H, W) of the jittered samples at view depth ``depth``: the inverse of
    :func:`rtdenoise.camera.project`, so the methods' reprojection finds the history of a static view (positions
    that disagree with the camera would reset every pixel every frame)."""
    h, w = depth.shape[-2:]
    z = depth.double()
    px = pixel_centres((w, h), jitter).double()  # (1, 2, H, W): pixel index + 0.5 + jitter
    k = focal_scale(cam.fov_x).view(-1, 1, 1, 1)
    x_cam = (0.5 - px[:, 0:1] / w) * z / k
    y_cam = (0.5 - px[:, 1:2] / h) * z / (k * (w / h))
    c = torch.cat([x_cam, y_cam, z], 1)
    m = cam.to_world.double()
    world = torch.einsum("bij,bjhw->bihw", m[:, :3, :3], c) + m[:, :3, 3, None, None]
    return world.float()


assert set(Frame.__dataclass_fields__) >= set(CHANNELS)
