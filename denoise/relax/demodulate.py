"""ReLAX inputs: the diffuse/specular split, NRD demodulation factors, hit-distance reconstruction."""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import Tensor

from rtdenoise.frame import Frame

from ..common.color import lerp, sanitize_radiance
from ..common.gbuffer import Guide, make_guide
from ..common import precision
from ..common.modulation import divide_by_factor, fill_absent, lobe_presence, sanitize_albedo
from ..common.taps import Padded

DEMOD_EPS = 1e-3


@dataclass
class Signals:
    color: Tensor  # sanitised input colour (kept on background)
    emission: Tensor | None
    diffuse: Tensor  # demodulated diffuse radiance
    specular: Tensor | None  # demodulated specular radiance, None when the scene has none
    diffuse_factor: Tensor
    specular_factor: Tensor | None
    diffuse_hitdist: Tensor | None
    specular_hitdist: Tensor | None
    guide: Guide
    dtype: torch.dtype
    compute_dtype: torch.dtype
    # per factor (diffuse, then specular): where the surface has the lobe (lobe_presence); None without factor_presence
    presence: list[Tensor] | None


def demodulation_factors(albedo: Tensor, f_env: Tensor, roughness: Tensor, nrd: bool = True
                         ) -> tuple[Tensor, Tensor]:
    """The (diffuse, specular) demodulation factors.

    ``nrd`` (setting ``nrd_factors``, the default): NRD's per-lobe factors, diffuse lerp(0.02, 1, (1 - F_env)
    albedo), specular lerp(0.02, 1, F_env lerp(0.1, 1, r)); F_env is format v1's ``specular_albedo`` (the
    directional albedo of the specular lobe) and the 0.02 floor keeps black surfaces filterable. Else both signals
    are divided by the surface's total directional albedo, albedo + F_env (floored at ``DEMOD_EPS`` by the
    division), the factor SVGF and A-SVGF use. Reprojection and the a-trous mix demodulated values across pixels and
    remodulate them with another pixel's factor, which keeps energy only where a signal is proportional to its
    factor. On the project's renders the per-lobe factors are (the total factor leaves texture in the signals, which
    the a-trous blurs); on the real-scene split they are not: ReLAX's temporal accumulation alone kept 0.976 of the
    classroom's energy with them, 1.017 with the total factor (docs/DENOISERS.md "ReLAX demodulation").
    """
    return factors_of(*lobe_coefficients(albedo, f_env, roughness, nrd), nrd)


def factors_of(c_d: Tensor, c_s: Tensor, nrd: bool) -> tuple[Tensor, Tensor]:
    """The factors of :func:`lobe_coefficients`: NRD's 0.02 floor (``nrd``), else the coefficients themselves."""
    return (lerp(0.02, 1.0, c_d), lerp(0.02, 1.0, c_s)) if nrd else (c_d, c_s)


def lobe_coefficients(albedo: Tensor, f_env: Tensor, roughness: Tensor, nrd: bool = True) -> tuple[Tensor, Tensor]:
    """What the (diffuse, specular) factors of :func:`demodulation_factors` are made of, before NRD's 0.02 floor:
    (1 - F_env) albedo and F_env lerp(0.1, 1, r) (``nrd``), else albedo + F_env twice. A lobe with coefficient 0
    reflects nothing, and its factor is the floor (:func:`..common.modulation.lobe_presence`)."""
    if nrd:
        return (1 - f_env) * albedo, f_env * lerp(0.1, 1.0, roughness)
    total = albedo + f_env
    return total, total


def reconstruct_hitdist(hitdist: Tensor, hit: Tensor) -> Tensor:
    """NRD hit-distance reconstruction (3x3): a 0 (= no hit recorded) takes the mean of its non-zero neighbours."""
    valid = (hitdist > 0).to(hitdist.dtype) * hit
    ph, pv = Padded(hitdist * valid, 1), Padded(valid, 1)
    s = sum(ph.tap(i, j) for j in (-1, 0, 1) for i in (-1, 0, 1))
    n = sum(pv.tap(i, j) for j in (-1, 0, 1) for i in (-1, 0, 1))
    return torch.where(valid > 0, hitdist, s / n.clamp_min(1)) * hit


def demodulate_signals(frame: Frame, max_radiance: float, nrd_factors: bool = True, factor_presence: bool = False
                       ) -> Signals:
    """Read the frame into ReLAX's signals (``nrd_factors``: :func:`demodulation_factors`). Without ``specular``
    (contents.specular false) the diffuse signal is colour minus emission and the whole specular path is skipped."""
    frame.require("color", "depth", "normal", "position")
    dtype = frame.color.dtype
    compute_dtype = precision.compute_dtype(dtype)
    g = make_guide(frame, compute_dtype, need_position=True, need_roughness=True)
    hit = g.hit
    color = sanitize_radiance(frame.color.to(compute_dtype), max_radiance)
    emission = None
    if frame.emission is not None:
        emission = sanitize_radiance(frame.emission.to(compute_dtype), max_radiance) * hit
    rough = g.roughness if g.roughness is not None else torch.ones_like(hit)
    albedo = sanitize_albedo(frame.albedo.to(compute_dtype)) if frame.albedo is not None else torch.ones_like(color)
    if frame.specular_albedo is not None:
        f_env = sanitize_albedo(frame.specular_albedo.to(compute_dtype))
    else:
        f_env = torch.full_like(color, 0.04)  # dielectric F0 when the producer gives none
    c_d, c_s = lobe_coefficients(albedo, f_env, rough, nrd_factors)
    fd, fs = factors_of(c_d, c_s, nrd_factors)
    one = torch.ones_like(color)
    fd, fs = torch.where(hit > 0, fd, one), torch.where(hit > 0, fs, one)
    rest = color if emission is None else (color - emission).clamp_min(0)
    spec = diff = None
    if frame.specular is not None:
        spec = sanitize_radiance(frame.specular.to(compute_dtype), max_radiance)
        diff = sanitize_radiance(frame.diffuse.to(compute_dtype), max_radiance) if frame.diffuse is not None else (
            rest - spec).clamp_min(0)
    else:
        diff = rest
    present = None
    if factor_presence:
        # where a lobe is absent (its signal 0) its factor is a placeholder: moved towards the lobe's factor of the
        # 3x3 samples whose surface has it, so a pixel starting afresh on a mirror's rim starts near the wall's
        total = albedo + f_env
        present = [lobe_presence(c_d, total, diff)]
        fd = fill_absent(fd, present[0], hit, lobe_presence(c_d, total))
        if spec is not None:
            present.append(lobe_presence(c_s, total, spec))
            fs = fill_absent(fs, present[1], hit, lobe_presence(c_s, total))
    def hd(t):
        return None if t is None else reconstruct_hitdist(
            torch.nan_to_num(t.to(compute_dtype), nan=0.0, posinf=0.0, neginf=0.0).clamp_min(0), hit)
    return Signals(color, emission, divide_by_factor(diff, fd, DEMOD_EPS),
                   None if spec is None else divide_by_factor(spec, fs, DEMOD_EPS), fd, None if spec is None else fs,
                   hd(frame.diffuse_hitdist), hd(frame.specular_hitdist) if spec is not None else None,
                   g, dtype, compute_dtype, present)
