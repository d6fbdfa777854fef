"""Input encoding of the network: sanitise, demodulate, log-encode HDR. Numerically safe at every extreme."""

from __future__ import annotations

import torch
from torch import Tensor

from rtdenoise.frame import Frame

ALBEDO_EPS = 0.01  # demodulation floor (SVGF uses 1e-3; 0.01 keeps log(illum) bounded for near-black albedo)
HDR_MAX = 65000.0  # clamp before encoding: fp16-safe and keeps 1e6 fireflies from saturating features


def sanitize(x: Tensor, hi: float = HDR_MAX) -> Tensor:
    """NaN -> 0, +-Inf -> clamp range; radiance clamped to [0, hi]."""
    return torch.nan_to_num(x, nan=0.0, posinf=hi, neginf=0.0).clamp(0.0, hi)


def log_encode(x: Tensor) -> Tensor:
    """HDR radiance -> log(1 + x): compresses 1e4 into ~9, keeps 0 at 0."""
    return torch.log1p(x)


def log_decode(y: Tensor) -> Tensor:
    return torch.expm1(y.clamp(max=11.1))  # expm1(11.1) ~ 6.6e4: fp16-finite


def demodulation_albedo(frame: Frame, with_specular: bool = False) -> Tensor:
    """Albedo used to demodulate: the diffuse albedo (+ specular albedo if the model takes it), floored; 1 on
    background. Depends only on the model's configured inputs, never on which extra channels happen to be loaded."""
    a = sanitize(frame.albedo, 1.0)
    if with_specular:
        a = (a + sanitize(frame.specular_albedo, 1.0)).clamp(max=1.0)
    hit = (frame.depth > 0) if frame.depth is not None else (a.sum(1, keepdim=True) > 0)
    return torch.where(hit, a.clamp_min(ALBEDO_EPS), torch.ones_like(a))


def emission_of(frame: Frame) -> Tensor:
    return sanitize(frame.emission) if frame.emission is not None else torch.zeros_like(frame.color)


def illumination(frame: Frame, with_specular: bool = False) -> Tensor:
    """(color - emission) / albedo, log-encoded: what the network filters.

    Computed in float32 whatever the frame's dtype (65000 / 0.01 overflows fp16) and cast back: log values are small.
    """
    f32 = frame.map(lambda t: t.float())
    c = sanitize(f32.color) - emission_of(f32)
    return log_encode(c.clamp_min(0) / demodulation_albedo(f32, with_specular)).to(frame.color.dtype)


def gbuffer_features(frame: Frame, inputs: list[str]) -> Tensor:
    """Per-pixel G-buffer features at input size, in a fixed order (see models.config.MODEL_INPUTS)."""
    feats = []
    for name in inputs:
        if name == "jitter":
            continue  # jitter enters through sample placement, not as a feature plane
        t = getattr(frame, name)
        if t is None:
            raise KeyError(f"model input {name!r} is not loaded for frame {frame.index}")
        t = torch.nan_to_num(t.float(), nan=0.0, posinf=0.0, neginf=0.0)
        if name == "depth":
            # scale-free: depth relative to the frame's mean hit depth, log-encoded
            hit = t > 0
            mean = (t * hit).sum((1, 2, 3), keepdim=True) / hit.sum((1, 2, 3), keepdim=True).clamp_min(1)
            t = torch.log1p(t / mean.clamp_min(1e-6)) * hit
        elif name == "motion":
            t = t.clamp(-64.0, 64.0) / 8.0
        elif name in ("albedo", "specular_albedo", "roughness"):
            t = t.clamp(0.0, 1.0)
        elif name == "normal":
            t = t.clamp(-1.0, 1.0)
        elif name == "emission":
            # where the emitters are and whether they are lit (the colour alone cannot tell a switched-off emitter
            # from a black surface), log-encoded like the illumination
            t = torch.log1p(t.clamp(0.0, HDR_MAX))
        feats.append(t.to(frame.color.dtype))
    return torch.cat(feats, 1) if feats else frame.color.new_zeros(frame.color.shape[0], 0, *frame.color.shape[-2:])


def feature_channels(inputs: list[str]) -> int:
    sizes = {"albedo": 3, "specular_albedo": 3, "normal": 3, "depth": 1, "roughness": 1, "motion": 2, "emission": 3,
             "jitter": 0}
    return sum(sizes[i] for i in inputs)
