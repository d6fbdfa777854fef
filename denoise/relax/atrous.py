"""ReLAX pass 6 (NRD RELAX_Atrous): 3x3 gaussian a-trous levels with plane-distance, lobe-angle, luminance and
(specular) roughness weights; variance from the accumulated moments (5x5 spatial estimate while h < 4)."""

from __future__ import annotations

import math

import torch
from torch import Tensor

from ..common.atrous import GAUSS3_NRD, Views, atrous_level
from ..common.color import luminance
from ..common.gbuffer import Guide
from ..common.taps import box_mean
from ..common.weights import luminance_exponent
from .history_fix import strided_5x5_mean
from .pack import history, moments
from .weights import geometry_weight, lobe_cos, normal_weight, roughness_weight


def variance_of(packed: Tensor, filtered: Tensor, hit: Tensor, branch_free: bool = False, of_mean: bool = False
                ) -> Tensor:
    """max(0, m2 - m1^2) of the moments; young pixels (h < 4, NRD's spatial variance estimation) use the 5x5 mean
    of the moments instead (E[m2] - E[m1]^2 over the box), boosted by max(1, 4 / (h + 1)) (NRD AtrousSmem), so
    their first frames are filtered hard; never below the 5x5 variance of the signal's luminance. ``of_mean``
    divides by the history length h (the variance of the accumulated mean). ``branch_free`` always computes the
    5x5 estimate (same result without the host-side "any pixel young?" test: the ONNX export)."""
    m = moments(packed)
    h = history(packed)
    var = (m[:, 1:2] - m[:, 0:1] ** 2).clamp_min(0)
    young = h < 4
    if branch_free or bool(young.any()):
        lum = luminance(filtered)
        mu = box_mean(lum, 2, hit)
        sv = (box_mean(lum * lum, 2, hit) - mu * mu).clamp_min(0)
        bm = box_mean(m, 2, hit)
        spatial = (bm[:, 1:2] - bm[:, 0:1] ** 2).clamp_min(0) * torch.clamp(4 / (h + 1), min=1.0)
        var = torch.where(young, torch.maximum(torch.maximum(spatial, sv), var), var)
    return var / h.clamp_min(1) if of_mean else var


def young_spatial_mean(signal: Tensor, packed: Tensor, guide: Guide, params, branch_free: bool = False) -> Tensor:
    """Pixels with h <= ``young_spatial_frames`` take the 5x5 mean of their neighbours with the diffuse lobe's
    normal weight and the plane-distance weight, for the specular signal too (NRD AtrousSmem's spatial variance
    branch, h < 4 there, filters the illumination it estimates the variance from; NRD's depth weight there is 1, a
    TODO in its code, so a silhouette would mix: the plane-distance weight keeps it from it). A roughness-0 pixel's
    own lobe admits no other normal, so without this its first frame is not spatially filtered at all."""
    young = history(packed) <= int(params.young_spatial_frames) + 0.5
    if not branch_free and not bool(young.any()):
        return signal
    cos_d = lobe_cos(torch.ones_like(guide.depth), params.lobe_angle_fraction, params.lobe_angle_slack_deg)
    return torch.where(young, strided_5x5_mean(signal, guide, cos_d, 1, params.depth_threshold), signal)


def relax_atrous(signal: Tensor, variance: Tensor, guide: Guide, roughness: Tensor | None, phi_l: Tensor,
                 params, specular: bool) -> Tensor:
    """``atrous_iterations`` levels at step 2^i of the 3x3 kernel {0.27901, 0.44198, 0.27901} (NRD). The diffuse
    normal weight tightens with the step: lobe fraction / sqrt(2^i) (NRD, ``lobe_fraction_per_step``)."""
    g = guide
    r = roughness if (specular and roughness is not None) else torch.ones_like(g.depth)
    cos_l = lobe_cos(r, params.lobe_angle_fraction, params.lobe_angle_slack_deg)
    for i in range(int(params.atrous_iterations)):
        step = 2 ** i
        if params.lobe_fraction_per_step and not specular and step > 1:
            cos_l = lobe_cos(r, params.lobe_angle_fraction / math.sqrt(step), params.lobe_angle_slack_deg)
        lum = luminance(signal)
        v = Views({"luminance": lum, "position": g.position, "normal": g.normal, "hit": g.hit, "roughness": r,
                   "variance": variance}, step)

        def weight(dx: int, dy: int, vw: Views) -> Tensor:
            w = (vw("hit", dx, dy) * g.hit
                 * geometry_weight(g.position, g.normal, g.depth, vw("position", dx, dy), params.depth_threshold)
                 * normal_weight(g.normal, vw("normal", dx, dy), cos_l)
                 * torch.exp(-luminance_exponent(
                     lum, vw("luminance", dx, dy), phi_l, variance,
                     vw("variance", dx, dy) if params.symmetric_luminance_weight else None)))
            if specular:
                w = w * roughness_weight(r, vw("roughness", dx, dy), params.roughness_fraction)
            return w

        signal, variance = atrous_level(signal, variance, step, GAUSS3_NRD, v, weight)
    return signal
