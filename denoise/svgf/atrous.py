"""SVGF pass 3 (Falcor SVGFAtrous): edge-avoiding a-trous levels guided by depth, normal and luminance/variance."""

from __future__ import annotations

import math

import torch
from torch import Tensor

from ..common.atrous import B3_SPLINE, Views, atrous_level, masked_gaussian3
from ..common.color import luminance
from ..common.gbuffer import Guide
from ..common.weights import depth_exponent, luminance_exponent, normal_power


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


def svgf_level(illum: Tensor, variance: Tensor, guide: Guide, params, level: int) -> tuple[Tensor, Tensor]:
    """One level i: 5x5 B3-spline taps at step 2^i."""
    step = 2 ** level
    return atrous_level(illum, variance, step, B3_SPLINE, atrous_views(illum, variance, guide, step),
                        svgf_weight(params, step))


def atrous(illum: Tensor, variance: Tensor, guide: Guide, params, levels: int, feedback_level: int
           ) -> tuple[Tensor, Tensor]:
    """``levels`` a-trous iterations; returns (filtered illumination, the feedback level's output for history)."""
    feedback = illum
    for i in range(levels):
        illum, variance = svgf_level(illum, variance, guide, params, i)
        if i == feedback_level:
            feedback = illum
    return illum, feedback
