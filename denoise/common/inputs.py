"""Reading a frame into what a filter works on: sanitised radiance, emission, the albedo demodulation factor."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import torch
from torch import Tensor

from rtdenoise.frame import Frame

from .color import demodulate, remodulate, sanitize_radiance
from .gbuffer import Guide, make_guide
from .precision import compute_dtype


@dataclass
class Prepared:
    color: Tensor  # sanitised radiance (B, 3, H, W) in the compute dtype
    emission: Tensor | None  # None when the scene has no emission (nothing to subtract or add back)
    factor: Tensor  # demodulation factor: albedo on hits, 1 on background (its colour is kept as seen)
    illumination: Tensor  # (color - emission) / max(factor, eps)
    guide: Guide
    dtype: torch.dtype  # the frame's storage dtype
    cdt: torch.dtype  # the compute dtype


def sanitize_albedo(albedo: Tensor) -> Tensor:
    return torch.nan_to_num(albedo, nan=0.0, posinf=1.0, neginf=0.0).clamp(0.0, 1.0)


def prepare(frame: Frame, max_radiance: float, albedo_eps: float, need_position: bool = False,
            specular_in_albedo: bool = False) -> Prepared:
    """SVGF's demodulation (ALGORITHMS.md): illumination = (color - emission) / max(albedo, 1e-3).

    With ``specular_in_albedo`` (and ``specular_albedo`` loaded) the factor is albedo + specular_albedo, the
    surface's total directional albedo: a metal has diffuse albedo 0, and the 1e-3 floor would amplify its
    radiance 1000x (moments ~1e6: they overflow a 16-bit history and swamp the luminance weights).
    Emission is only read when the frame carries it (the runner loads it only when ``contents.emission``).
    """
    frame.require("color")
    dtype = frame.color.dtype
    cdt = compute_dtype(dtype)
    color = sanitize_radiance(frame.color.to(cdt), max_radiance)
    guide = make_guide(frame, cdt, need_position=need_position)
    emission = None
    if frame.emission is not None:
        emission = sanitize_radiance(frame.emission.to(cdt), max_radiance) * guide.hit
    if frame.albedo is not None:
        albedo = sanitize_albedo(frame.albedo.to(cdt))
        if specular_in_albedo and frame.specular_albedo is not None:
            albedo = (albedo + sanitize_albedo(frame.specular_albedo.to(cdt))).clamp_max(1.0)
        factor = torch.where(guide.hit > 0, albedo, torch.ones_like(color))
    else:
        factor = torch.ones_like(color)
    signal = color if emission is None else (color - emission).clamp_min(0)
    return Prepared(color, emission, factor, demodulate(signal, factor, albedo_eps), guide, dtype, cdt)


def output_size(frame: Frame) -> tuple[int, int] | None:
    """(W, H) the method must return: ``frame.extras['output_size']`` (set by the runner from sequence.json)."""
    s = frame.extras.get("output_size") if frame.extras else None
    return None if s is None else (int(s[0]), int(s[1]))


def samples_per_pixel(frame: Frame) -> float:
    """Samples per pixel of ``frame.color``: ``frame.extras['spp']`` (set by the runner from sequence.json), else 1."""
    s = frame.extras.get("spp") if frame.extras else None
    return 1.0 if s is None else float(s)


def factors_of(prep: Prepared) -> Tensor:
    """The remodulation factors packed (B, 3 or 6, H, W): albedo factor, then emission when the scene has it."""
    return prep.factor if prep.emission is None else torch.cat([prep.factor, prep.emission], 1)


def with_factors(prep: Prepared, factors: Tensor) -> Prepared:
    """``prep`` remodulating with ``factors`` (packed as :func:`factors_of`) instead of its own."""
    return dataclasses.replace(prep, factor=factors[:, 0:3],
                               emission=None if prep.emission is None else factors[:, 3:6])


def remodulated(illumination: Tensor, prep: Prepared, albedo_eps: float) -> Tensor:
    """Inverse of :func:`prepare`: illumination * max(albedo, eps) + emission on hits; background as seen."""
    out = remodulate(illumination, prep.factor, albedo_eps)
    if prep.emission is not None:
        out = out + prep.emission
    return torch.where(prep.guide.hit > 0, out, prep.color)
