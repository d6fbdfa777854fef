"""A-SVGF step: gradients (from ``gradient_samples``, else ``reshade``) -> lambda -> SVGF temporal with adaptive alpha and history shrink ->
variance -> a-trous with a per-pixel level count -> remodulate."""

from __future__ import annotations

import torch
from torch import Tensor

from rtdenoise.frame import Frame

from ..common.color import luminance
from ..common.taps import box_sum
from ..common.precision import encode_moments, storer
from ..common.checks import check_frame
from ..common.modulation import demodulate, remodulate
from ..common.reproject import PrevGeometry, guard_history
from ..svgf.atrous import atrous
from ..svgf.filter_moments import estimate_variance
from ..svgf.reproject import temporal_accumulate
from .adaptive_atrous import adaptive_atrous, dense_adaptive_atrous, level_count
from .gradients import GradientChain, forward_gradient_lambda, gradient_lambda
from .params import ASVGFParams, ASVGFState

CHANNELS = ("color", "albedo", "specular_albedo", "normal", "depth", "position", "motion", "object_id")


def channels(contents, present) -> list[str]:
    """The gradient inputs (``gradient_samples``, ``reshade``) only where shading can change under a fixed surface:
    moving objects (shadows), changing lights, or specular seen from a moving camera; without them A-SVGF runs
    SVGF's temporal filter."""
    names = list(CHANNELS)
    if contents is None or contents.emission:
        names.append("emission")
    if contents is None or contents.moving_objects or contents.changing_lights or (
            contents.specular and contents.moving_camera):
        names += ["gradient_samples", "reshade"]
    return [n for n in names if n in present]


def step(frame: Frame, state: ASVGFState | None, params: ASVGFParams, branch_free: bool = False
         ) -> tuple[Tensor, ASVGFState]:
    """Denoise one frame with A-SVGF (inputs as :func:`..svgf.step.step`, plus ``gradient_samples`` or
    ``reshade`` when present: ``params.forward_gradients`` picks where both are).

    ``branch_free``: as SVGF's (the ONNX export); the adaptive levels then run in the dense masked form
    (:func:`.adaptive_atrous.dense_adaptive_atrous`, equal to the compacted one) and ``stats`` is None.

    Returns (colour (B, 3, H_out, W_out), new :class:`ASVGFState` with ``antilag``, ``level_count``, ``stats``).
    """
    if not branch_free:
        check_frame(frame, "asvgf.step", "depth", "normal")
    demod = demodulate(frame, params.max_radiance, params.albedo_eps, need_position=frame.camera is not None,
                       specular_in_albedo=params.specular_in_albedo)
    state, ok = guard_history(state, frame, branch_free)
    lam_prev = lam_here = None  # lambda on the previous frame's grid (reshade) or on this one (gradient_samples)
    if state is not None and frame.gradient_samples is not None and params.forward_gradients:
        lam_here = forward_gradient_lambda(frame.gradient_samples, demod.guide, GradientChain.of_asvgf(params),
                                           params.max_radiance)
    elif state is not None and frame.reshade is not None and state.luminance is not None:
        lam_prev = gradient_lambda(frame.reshade, state.luminance.to(demod.compute_dtype), state.prev,
                                   GradientChain.of_asvgf(params), params.max_radiance)
    illum, moments, h, antilag, conf = temporal_accumulate(frame, demod, state, params, lam_prev, history_ok=ok,
                                                           antilag_here=lam_here)
    illum, variance = estimate_variance(illum, moments, h, demod.guide, params, branch_free=branch_free)
    counts = level_count(illum, variance, demod.guide.hit, params) if params.adaptive_levels else None
    stats = None
    if not branch_free:
        filtered, feedback, stats = adaptive_atrous(illum, variance, demod.guide, params, counts, params.feedback_level)
    elif counts is not None:
        filtered, feedback = dense_adaptive_atrous(illum, variance, demod.guide, params, counts, params.feedback_level)
    else:
        filtered, feedback = atrous(illum, variance, demod.guide, params, params.levels, params.feedback_level)
    out, factor_state = remodulate(
        [filtered], [demod.factor], demod.emission, demod.color, demod.guide.hit, params.albedo_eps, frame, params,
        None if state is None else state.factors,
        lamp_restart(conf, antilag, demod.emission) if params.antilag_factors else conf,
        ok, demod.guide, None if state is None else state.prev)
    store = storer(demod.dtype)
    new_state = ASVGFState(store(feedback), store(encode_moments(moments)), store(h),
                           PrevGeometry.of(demod.guide, frame.jitter, frame.camera, store),
                           factors=None if factor_state is None else store(factor_state),
                           valid=None if ok is None else torch.ones_like(state.valid),
                           luminance=store(luminance(demod.color)),
                           antilag=None if antilag is None else antilag.detach(),
                           level_count=None if counts is None else counts, stats=stats)
    return store(out), new_state


def lamp_restart(conf: Tensor, antilag: Tensor | None, emission: Tensor | None) -> Tensor:
    """The factors' history confidence ``conf`` (B, 1, H, W) x (1 - lambda) within 1 px of this frame's emitting
    samples (``antilag_factors``): a lamp that came on or changed brightness restarts its emission history. Only
    there: elsewhere lambda (which a firefly raises too) would restart the albedo for nothing."""
    if antilag is None or emission is None:
        return conf
    near = (box_sum((emission.amax(1, keepdim=True) > 0).to(conf.dtype), 1) > 0).to(conf.dtype)
    return conf * (1 - antilag.to(conf.dtype) * near)
