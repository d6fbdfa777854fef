"""Training clips from format-v1 sequences: K consecutive frames, random crops that keep motion consistent,
flips/90-degree rotations that transform motion, jitter and normals correctly, exposure augmentation.

Sampling is a pure function of (seed, sample number), so a resumed run sees exactly the clips an uninterrupted
run would have seen, and ranks of a distributed run see disjoint samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
import torch
from torch import Tensor
from torch.utils.data import Dataset, Sampler

from rtdenoise.frame import Frame
from rtdenoise.sequence import Sequence

# Channels that are images of radiance (scaled by exposure augmentation).
RADIANCE = ("color", "emission", "diffuse", "specular", "reshade")


def crop_step(scale: float) -> int:
    """Smallest k such that k * scale is an integer: input crop origins and sizes are multiples of it."""
    return Fraction(scale).limit_denominator(10).denominator


@dataclass
class Clip:
    """A batch of clips: ``inputs[name]`` (B, K, C, h, w), ``jitter`` (B, K, 2), ``reference`` (B, K, 3, Ho, Wo)."""

    inputs: dict[str, Tensor]
    jitter: Tensor
    reference: Tensor

    def frame(self, t: int) -> Frame:
        return Frame(**{n: v[:, t] for n, v in self.inputs.items()}, jitter=self.jitter[:, t], index=t)

    def to(self, device) -> "Clip":
        return Clip({n: v.to(device) for n, v in self.inputs.items()}, self.jitter.to(device), self.reference.to(device))


def collate(samples: list[dict]) -> Clip:
    names = samples[0]["inputs"].keys()
    return Clip(
        {n: torch.stack([s["inputs"][n] for s in samples]) for n in names},
        torch.stack([s["jitter"] for s in samples]),
        torch.stack([s["reference"] for s in samples]),
    )


def _camera_axes(to_world: list[list[float]]) -> Tensor:
    """Rows: camera +x (left), +y (up), +z (forward) in world space."""
    m = torch.tensor(to_world, dtype=torch.float32)
    return m[:3, :3].T.contiguous()


def transform_vectors(v: Tensor, a: Tensor) -> Tensor:
    """Apply the image-space 2x2 map ``a`` to per-pixel 2-vectors (K, 2, h, w) (motion)."""
    return torch.einsum("ij,kjhw->kihw", a, v)


def transform_normals(n: Tensor, a: Tensor, axes: Tensor) -> Tensor:
    """World normals (K, 3, h, w) under an image flip/rotation: the world turns about the camera's forward axis.

    Image x (right) is camera -x (left), image y (down) is camera -y (up); the camera-space (x, y) components
    therefore transform by the same 2x2 map as image vectors.
    """
    cam = torch.einsum("ij,kjhw->kihw", axes, n)  # components along left, up, forward
    xy = torch.einsum("ij,kjhw->kihw", a, cam[:, :2])
    cam = torch.cat([xy, cam[:, 2:]], 1)
    return torch.einsum("ji,kjhw->kihw", axes, cam)


# (flip_x, rot90 count) -> image-space 2x2 map on (x right, y down) vectors
def _aug_matrix(flip: bool, rot: int) -> Tensor:
    a = torch.eye(2)
    if flip:
        a = torch.tensor([[-1.0, 0.0], [0.0, 1.0]]) @ a
    r = torch.tensor([[0.0, 1.0], [-1.0, 0.0]])  # torch.rot90(k=1, dims=(-2, -1)): (x, y) -> (y, W - x)
    for _ in range(rot % 4):
        a = r @ a
    return a


def _apply_image_aug(x: Tensor, flip: bool, rot: int) -> Tensor:
    if flip:
        x = torch.flip(x, dims=(-1,))
    return torch.rot90(x, rot, dims=(-2, -1)) if rot else x


class ClipDataset(Dataset):
    """Clips of ``clip_frames`` consecutive frames from a list of sequences of one scale.

    Args:
        sequences: sequence folders (same scale).
        channels: input channels to load (only these are decoded).
        clip_frames: K, the truncated-BPTT length (plus ``warmup`` frames run before it without gradients).
        crop: output-size crop (square) or None for whole frames.
        augment: flips, rotations (square crops only), exposure 2^U(-exposure, exposure).
        seed: sampling seed.
        batch: with ``mixed_scales`` (a model that serves every scale) the sequences may have several scales;
            each batch of ``batch`` consecutive samples then draws one scale (its crops stack), each sample its
            own sequence of that scale. ``scale`` is then None.
    """

    def __init__(self, sequences: list[Path], channels: list[str], clip_frames: int, crop: int | None = None,
                 augment: bool = True, exposure: float = 1.0, seed: int = 0, warmup: int = 0,
                 mixed_scales: bool = False, batch: int = 1):
        self.seqs = [Sequence(p) for p in sequences]
        if not self.seqs:
            raise ValueError("no training sequences")
        scales = sorted({s.meta.scale for s in self.seqs})
        if len(scales) != 1 and not mixed_scales:
            raise ValueError(f"training sequences mix scales {scales}; train one scale per run")
        self.scale = scales[0] if len(scales) == 1 else None
        self.by_scale = [[i for i, s in enumerate(self.seqs) if s.meta.scale == sc] for sc in scales]
        self.batch = batch
        self.channels = list(dict.fromkeys(channels))
        self.length = clip_frames + warmup
        for s in self.seqs:
            if len(s) < self.length:
                raise ValueError(f"{s.path}: {len(s)} frames, a clip needs {self.length}")
            missing = [c for c in self.channels if not s.has(c)]
            if missing:
                raise ValueError(f"{s.path}: lacks channels {missing} the model needs")
        self.crop = crop
        self.augment = augment
        self.exposure = exposure
        self.seed = seed
        self._cache: dict[tuple[int, int], tuple[dict[str, Tensor], Tensor, Tensor]] = {}

    def __len__(self) -> int:  # nominal: samples are drawn by number, see StepSampler
        return 1 << 62

    def _frame(self, si: int, fi: int):
        key = (si, fi)
        if key not in self._cache:
            s = self.seqs[si]
            f = s.frame(fi, channels=self.channels)
            ref = s.reference(fi).color[0]
            self._cache[key] = ({n: getattr(f, n)[0] for n in self.channels}, f.jitter[0], ref)
        return self._cache[key]

    def __getitem__(self, n: int) -> dict:
        g = np.random.default_rng([self.seed, int(n)])
        si = int(g.integers(len(self.seqs)))
        if len(self.by_scale) > 1:  # one scale per batch (drawn from the batch number), a sequence per sample
            group = self.by_scale[int(np.random.default_rng([self.seed, int(n) // self.batch, 1]).integers(
                len(self.by_scale)))]
            si = group[int(g.integers(len(group)))]
        s = self.seqs[si]
        scale = s.meta.scale
        k = crop_step(scale)
        start = int(g.integers(len(s) - self.length + 1))
        w, h = s.meta.input_size
        if self.crop:
            cin = max(k, int(round(self.crop / scale / k)) * k)
            cin = min(cin, (w // k) * k, (h // k) * k)
            # the origins whose output crop fits: input_size = round(output_size / scale), so at scale 3 a 43-px
            # input spans 129 "output" px of a 128-px frame and the last input origins would overrun it
            ow_, oh_ = s.meta.output_size
            cout = round(cin * scale)
            x0 = int(g.integers(min(w - cin, math.floor((ow_ - cout) / scale)) // k + 1)) * k
            y0 = int(g.integers(min(h - cin, math.floor((oh_ - cout) / scale)) // k + 1)) * k
            cw = ch = cin
        else:
            x0 = y0 = 0
            cw, ch = w, h
        ox, oy = round(x0 * scale), round(y0 * scale)
        ow, oh = round(cw * scale), round(ch * scale)
        flip = bool(g.integers(2)) if self.augment else False
        rot = int(g.integers(4)) if (self.augment and cw == ch) else 0
        gain = float(2.0 ** g.uniform(-self.exposure, self.exposure)) if self.augment else 1.0

        frames = [self._frame(si, start + t) for t in range(self.length)]
        inputs = {n: torch.stack([f[0][n][:, y0:y0 + ch, x0:x0 + cw] for f in frames]) for n in self.channels}
        jitter = torch.stack([f[1] for f in frames])
        ref = torch.stack([f[2][:, oy:oy + oh, ox:ox + ow] for f in frames])
        if flip or rot:
            a = _aug_matrix(flip, rot)
            axes = _camera_axes(s.meta.per_frame[start].camera.to_world)
            for n in list(inputs):
                v = _apply_image_aug(inputs[n], flip, rot)
                if n == "motion":
                    v = transform_vectors(v, a)
                elif n == "normal":
                    v = transform_normals(v, a, axes)
                inputs[n] = v.contiguous()
            jitter = (a @ jitter.T).T.contiguous()
            ref = _apply_image_aug(ref, flip, rot).contiguous()
        if gain != 1.0:
            for n in RADIANCE:
                if n in inputs:
                    inputs[n] = inputs[n] * gain
            ref = ref * gain
        return {"inputs": inputs, "jitter": jitter, "reference": ref}


class StepSampler(Sampler[int]):
    """Sample numbers for steps start_step, start_step + 1, ...: rank r of R takes its own slice of each step."""

    def __init__(self, start_step: int, steps: int, batch: int, rank: int = 0, world: int = 1):
        self.start, self.steps, self.batch, self.rank, self.world = start_step, steps, batch, rank, world

    def __iter__(self):
        for step in range(self.start, self.steps):
            base = (step * self.world + self.rank) * self.batch
            yield from range(base, base + self.batch)

    def __len__(self) -> int:
        return max(0, self.steps - self.start) * self.batch
