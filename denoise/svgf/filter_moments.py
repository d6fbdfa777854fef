"""SVGF pass 2 (Falcor SVGFFilterMoments): variance from the moments, or from a 7x7 neighbourhood while h < 4."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import Tensor

from ..common.atrous import Views
from ..common.color import luminance
from ..common.gbuffer import Guide
from ..common.taps import Padded
from ..common.weights import depth_exponent, dot3, normal_power


def temporal_variance(moments: Tensor) -> Tensor:
    """max(0, E[L^2] - E[L]^2) (clamped: rounding below 0 would make sqrt give 0 and the weights 0/0)."""
    return (moments[:, 1:2] - moments[:, 0:1] ** 2).clamp_min(0)


def spatial_estimate(illum: Tensor, moments: Tensor, h: Tensor, guide: Guide, params) -> tuple[Tensor, Tensor]:
    """7x7 bilateral estimate for young pixels (Falcor): weights exp(-|dl| / sigma_l - |dz| / (3 fwidth z |p-q|))
    * max(0, n.n)^sigma_n, illumination and moments averaged, variance boosted by 4 / h.

    One exp per tap (the normal's pow as sigma_n log(.) inside it), the depth denominators once per tap
    distance, every tap a view of two padded stacks; equal to :func:`reference_spatial_estimate`."""
    r = int(params.spatial_variance_radius)
    lum = luminance(illum)
    hh, ww = lum.shape[-2:]
    hit = guide.hit
    # what is averaged and compared (illumination 3, moments 2, luminance 1) apart from the geometry (depth 1,
    # normal 3, hit 1), which needs no gradient: a tap's slice costs the backward pass a copy of the first only
    signal = F.pad(torch.cat([illum, moments, lum], 1), (r, r, r, r))
    geometry = F.pad(torch.cat([guide.depth, guide.normal, hit], 1), (r, r, r, r))
    depth_scale = 3.0 * guide.dz.clamp_min(1e-8)
    inv_sigma_l = 1 / params.sigma_l
    inv_depth = {}
    num = torch.cat([illum, moments], 1)
    den = torch.ones_like(lum)
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx == 0 and dy == 0:
                continue
            q = signal[..., r + dy: r + dy + hh, r + dx: r + dx + ww]
            g = geometry[..., r + dy: r + dy + hh, r + dx: r + dx + ww]
            cls = (min(abs(dx), abs(dy)), max(abs(dx), abs(dy)))
            if cls not in inv_depth:
                inv_depth[cls] = 1 / (depth_scale * math.hypot(dx, dy) + 1e-6)
            e = ((lum - q[:, 5:6]).abs() * inv_sigma_l + (guide.depth - g[:, 0:1]).abs() * inv_depth[cls]
                 - params.sigma_n * torch.log(dot3(guide.normal, g[:, 1:4]).clamp(1e-8, 1.0)))
            w = torch.exp(-e) * g[:, 4:5] * hit
            num = num + w * q[:, 0:5]
            den = den + w
    num_i, num_m = (num / den).split([3, 2], 1)
    var = temporal_variance(num_m) * (float(params.variance_history) / h.clamp_min(1))
    return num_i, var


def reference_spatial_estimate(illum: Tensor, moments: Tensor, h: Tensor, guide: Guide, params) -> tuple[Tensor, Tensor]:
    """:func:`spatial_estimate` tap by tap through the shared weight functions: the reference form."""
    r = int(params.spatial_variance_radius)
    lum = luminance(illum)
    v = Views({"depth": guide.depth, "normal": guide.normal, "hit": guide.hit, "luminance": lum}, r)
    pi, pm = Padded(illum, r), Padded(moments, r)
    hp = guide.hit
    num_i, num_m, den = illum.clone(), moments.clone(), torch.ones_like(lum)
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx == 0 and dy == 0:
                continue
            e = ((lum - v("luminance", dx, dy)).abs() / params.sigma_l
                 + depth_exponent(guide.depth, v("depth", dx, dy), 3.0, guide.dz, math.hypot(dx, dy)))
            w = (torch.exp(-e) * normal_power(guide.normal, v("normal", dx, dy), params.sigma_n) * v("hit", dx, dy)
                 * hp)
            num_i = num_i + w * pi.tap(dx, dy)
            num_m = num_m + w * pm.tap(dx, dy)
            den = den + w
    m = num_m / den
    var = temporal_variance(m) * (float(params.variance_history) / h.clamp_min(1))
    return num_i / den, var


def mean_variance_factor(h: Tensor, params) -> Tensor:
    """Variance of the temporally integrated colour relative to one sample's: 1/h while alpha = 1/h (a running
    mean), alpha / (2 - alpha) once the exponential average settles (iid samples)."""
    a = params.alpha_color
    return torch.maximum(1 / h.clamp_min(1), a / (2 - a))


def estimate_variance(illum: Tensor, moments: Tensor, h: Tensor, guide: Guide, params, branch_free: bool = False
                      ) -> tuple[Tensor, Tensor]:
    """(illumination, variance): temporal variance where h >= variance_history, the spatial estimate below; with
    ``variance_of_mean`` scaled to the variance of the integrated colour (:func:`mean_variance_factor`).

    The 7x7 pass is skipped when no surface pixel is young (a host-side test), except with ``branch_free`` (the
    ONNX export), which always runs it and keeps the same result with ``where``. Background pixels (``hit`` 0,
    history length 1) are not young: there the 7x7 weights are all 0 and the estimate equals the temporal
    variance of their single sample (0), so a view with sky does not run the pass every frame."""
    var = temporal_variance(moments)
    young = (h < params.variance_history) & (guide.hit > 0)
    if params.variance_history > 0 and (branch_free or bool(young.any())):
        s_illum, s_var = spatial_estimate(illum, moments, h, guide, params)
        if params.spatial_filters_color:  # Falcor replaces the colour too; the paper estimates only the variance
            illum = torch.where(young, s_illum, illum)
        var = torch.where(young, s_var, var)
    if params.variance_of_mean:
        var = var * mean_variance_factor(h, params)
    return illum, var
