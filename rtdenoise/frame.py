"""The one frame type passed between stages: a dataclass of (B, C, H, W) tensors named as in format v1."""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Iterator

import torch
from torch import Tensor

from .channels import CHANNELS


@dataclass
class Camera:
    """Per-frame camera, batched: ``to_world`` (B, 4, 4) row-major, Mitsuba convention; ``fov_x`` (B,) degrees."""

    to_world: Tensor
    fov_x: Tensor
    near: Tensor
    far: Tensor

    def to(self, device=None) -> "Camera":
        return Camera(*(t.to(device) for t in (self.to_world, self.fov_x, self.near, self.far)))


@dataclass
class Frame:
    """One input frame (or a batch of frames of equal size).

    Every channel field is ``None`` when it was not loaded or is not in the sequence; loaded ones are
    (B, C, H, W) tensors with C as in :mod:`rtdenoise.channels`. ``jitter`` is (B, 2) in input pixels
    (x right, y down); ``index`` the frame number within its sequence.
    """

    color: Tensor | None = None
    albedo: Tensor | None = None
    specular_albedo: Tensor | None = None
    normal: Tensor | None = None
    depth: Tensor | None = None
    position: Tensor | None = None
    motion: Tensor | None = None
    roughness: Tensor | None = None
    emission: Tensor | None = None
    diffuse: Tensor | None = None
    specular: Tensor | None = None
    diffuse_hitdist: Tensor | None = None
    specular_hitdist: Tensor | None = None
    object_id: Tensor | None = None
    reshade: Tensor | None = None
    gradient_samples: Tensor | None = None
    camera: Camera | None = None
    jitter: Tensor | None = None
    index: int = 0
    extras: dict = field(default_factory=dict)

    def present(self) -> list[str]:
        """Names of the loaded channels."""
        return [n for n in CHANNELS if getattr(self, n) is not None]

    def items(self) -> Iterator[tuple[str, Tensor]]:
        for n in self.present():
            yield n, getattr(self, n)

    @property
    def size(self) -> tuple[int, int]:
        """(W, H) of the loaded channels."""
        for _, t in self.items():
            return t.shape[-1], t.shape[-2]
        raise ValueError("frame has no channels loaded")

    def require(self, *names: str) -> None:
        missing = [n for n in names if getattr(self, n) is None]
        if missing:
            raise KeyError(f"frame {self.index}: channels {missing} are needed but not loaded (present: {self.present()})")

    def map(self, fn) -> "Frame":
        """Apply ``fn`` to every loaded channel tensor (and the jitter/camera are kept)."""
        return replace(self, **{n: fn(t) for n, t in self.items()})

    def to(self, device=None, dtype: torch.dtype | None = None) -> "Frame":
        out = self.map(lambda t: t.to(device=device, dtype=dtype))
        if self.camera is not None:
            out.camera = self.camera.to(device)
        if self.jitter is not None:
            out.jitter = self.jitter.to(device)
        return out


CHANNEL_FIELDS = tuple(f.name for f in fields(Frame) if f.name in CHANNELS)
assert CHANNEL_FIELDS == tuple(CHANNELS), "Frame fields must follow the channel registry"


def stack_frames(frames: list[Frame]) -> Frame:
    """Concatenate frames of equal size along the batch axis (channels present in all of them)."""
    names = set(frames[0].present())
    for f in frames[1:]:
        names &= set(f.present())
    out = Frame(index=frames[0].index, **{n: torch.cat([getattr(f, n) for f in frames], 0) for n in CHANNELS if n in names})
    if all(f.jitter is not None for f in frames):
        out.jitter = torch.cat([f.jitter for f in frames], 0)
    if all(f.camera is not None for f in frames):
        cams = [f.camera for f in frames]
        out.camera = Camera(*(torch.cat([getattr(c, k) for c in cams], 0) for k in ("to_world", "fov_x", "near", "far")))
    return out
