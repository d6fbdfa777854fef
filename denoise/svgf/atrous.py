"""SVGF pass 3 (Falcor SVGFAtrous): edge-avoiding a-trous levels guided by depth, normal and luminance/variance.

:func:`svgf_level` is the level the steps run: SVGF's weight (:func:`svgf_weight`) computed in one pass over the
taps with what does not depend on the tap taken out of the loop, so it reads each buffer once per tap and runs
one exp per tap. :func:`reference_svgf_level` is the same level through the generic
:func:`..common.atrous.atrous_level` with :func:`svgf_weight`, kept as the reference the fused form must equal
(tests/test_fused_passes.py: outputs and parameter gradients to 1e-5 on real renders).
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import Tensor

from ..common.atrous import B3_SPLINE, Views, atrous_level, masked_gaussian3
from ..common.color import luminance
from ..common.gbuffer import Guide
from ..common.weights import EPS, depth_exponent, dot3, luminance_exponent, normal_power


def svgf_weight(params, step: int):
    """SVGF eq. 3-5: w = exp(-|l_p - l_q| / (sigma_l sqrt(g3x3(var_p)) + eps) - |z_p - z_q| / (sigma_z |dz.(p-q)|
    + eps)) * max(0, n_p . n_q)^sigma_n, times the tap's hit mask (background never mixes into surfaces)."""

    def weight(dx: int, dy: int, v: Views) -> Tensor:
        c = v.centre
        var_q = v("prefiltered_variance", dx, dy) if params.symmetric_luminance_weight else None
        e = (luminance_exponent(c["luminance"], v("luminance", dx, dy), params.sigma_l, c["prefiltered_variance"],
                                var_q)
             + depth_exponent(c["depth"], v("depth", dx, dy), params.sigma_z, c["depth_width"], math.hypot(dx, dy)))
        return (torch.exp(-e) * normal_power(c["normal"], v("normal", dx, dy), params.sigma_n) * v("hit", dx, dy)
                * c["hit"])

    return weight


def atrous_views(illum: Tensor, variance: Tensor, guide: Guide, step: int) -> Views:
    """Shifted views for one level: luminance, prefiltered variance (Falcor: 3x3 gaussian each level), geometry."""
    gvar = masked_gaussian3(variance, guide.hit)
    return Views({"luminance": luminance(illum), "prefiltered_variance": gvar, "depth": guide.depth,
                  "depth_width": guide.dz, "normal": guide.normal, "hit": guide.hit}, 2 * step)


def reference_svgf_level(illum: Tensor, variance: Tensor, guide: Guide, params, level: int) -> tuple[Tensor, Tensor]:
    """One level i, 5x5 B3-spline taps at step 2^i, through the generic a-trous level (the reference form)."""
    step = 2 ** level
    return atrous_level(illum, variance, step, B3_SPLINE, atrous_views(illum, variance, guide, step),
                        svgf_weight(params, step))


# the channels of the two padded stacks a level reads its taps from (:func:`svgf_level`), in order: what the level
# filters (differentiable in the knobs through the history) and the geometry (never), kept apart so a tap's slice
# costs the backward pass a zero-filled copy of the first only
_SIGNAL = {"illumination": 3, "variance": 1, "luminance": 1, "half_variance": 1}
_GEOMETRY = {"depth": 1, "normal": 3, "hit": 1}


def svgf_level(illum: Tensor, variance: Tensor, guide: Guide, params, level: int) -> tuple[Tensor, Tensor]:
    """One level i: 5x5 B3-spline taps at step 2^i, SVGF's weight (:func:`svgf_weight`) in one exp per tap.

    Per tap w = k exp(-|l_p - l_q| / (sigma_l sqrt(var) + eps) - |z_p - z_q| / (sigma_z fwidth(z_p) d + 1e-6)
    + sigma_n log n_p.n_q) hit_q hit_p, the same terms as :func:`svgf_weight`: pow is written as exp of
    sigma_n log(.) inside the one exp, the depth denominators are computed once per pixel for each of the level's
    5 tap distances d, and every tap is a view of two zero-padded stacks of the buffers (one pad each per level).
    The prefiltered variance is >= 0 (a clamped variance through positive weights), so the mean of both ends'
    needs no clamp."""
    step = 2 ** level
    r = 2 * step
    h, w = illum.shape[-2:]
    hit = guide.hit
    symmetric = bool(params.symmetric_luminance_weight)
    half_var = 0.5 * masked_gaussian3(variance, hit)
    lum = luminance(illum)
    pad = (r, r, r, r)
    signal = F.pad(torch.cat([illum, variance, lum, half_var], 1), pad)
    geometry = F.pad(torch.cat([guide.depth, guide.normal, hit], 1), pad)
    depth_scale = params.sigma_z * guide.dz.clamp_min(1e-8)
    inv_depth = {}  # 1 / (sigma_z fwidth(z) d + 1e-6) per tap distance class (|i|, |j|)
    centre_var = half_var + EPS if symmetric else (2 * half_var).clamp_min(0) + EPS
    if not symmetric:
        inv_lum = 1 / (params.sigma_l * torch.sqrt(centre_var) + EPS)
    k = B3_SPLINE
    kc = k[2] * k[2]
    num = kc * illum
    den = torch.full_like(lum, kc)
    vnum = (kc * kc) * variance
    for j in range(-2, 3):
        for i in range(-2, 3):
            if i == 0 and j == 0:
                continue
            y, x = r + j * step, r + i * step
            q = dict(zip(_SIGNAL, signal[..., y: y + h, x: x + w].split(list(_SIGNAL.values()), 1)))
            q.update(zip(_GEOMETRY, geometry[..., y: y + h, x: x + w].split(list(_GEOMETRY.values()), 1)))
            cls = (min(abs(i), abs(j)), max(abs(i), abs(j)))
            if cls not in inv_depth:
                inv_depth[cls] = 1 / (depth_scale * math.hypot(i * step, j * step) + 1e-6)
            lum_scale = (1 / (params.sigma_l * torch.sqrt(centre_var + q["half_variance"]) + EPS) if symmetric
                         else inv_lum)
            e = ((lum - q["luminance"]).abs() * lum_scale + (guide.depth - q["depth"]).abs() * inv_depth[cls]
                 - params.sigma_n * torch.log(dot3(guide.normal, q["normal"]).clamp(1e-8, 1.0)))
            kw = (k[i + 2] * k[j + 2]) * torch.exp(-e) * q["hit"] * hit
            num = num + kw * q["illumination"]
            den = den + kw
            vnum = vnum + kw * kw * q["variance"]
    return num / den, vnum / (den * den)


def atrous(illum: Tensor, variance: Tensor, guide: Guide, params, levels: int, feedback_level: int
           ) -> tuple[Tensor, Tensor]:
    """``levels`` a-trous iterations; returns (filtered illumination, the feedback level's output for history)."""
    feedback = illum
    for i in range(levels):
        illum, variance = svgf_level(illum, variance, guide, params, i)
        if i == feedback_level:
            feedback = illum
    return illum, feedback
