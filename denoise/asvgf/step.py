"""A-SVGF step: gradients (from ``reshade``) -> lambda -> SVGF temporal with adaptive alpha and history shrink ->
variance -> a-trous with a per-pixel level count -> modulate."""

from __future__ import annotations

from torch import Tensor

from rtdenoise.frame import Frame

from ..common.color import luminance
from ..common.inputs import prepare
from ..common.precision import storer
from ..common.reproject import PrevGeometry
from ..svgf.filter_moments import estimate_variance
from ..svgf.reproject import temporal_accumulate
from ..svgf.step import remodulated_output
from .adaptive_atrous import adaptive_atrous, level_count
from .gradients import gradient_lambda
from .params import ASVGFParams, ASVGFState

CHANNELS = ("color", "albedo", "specular_albedo", "normal", "depth", "position", "motion", "object_id")


def channels(contents, present) -> list[str]:
    """``reshade`` only where shading can change under a fixed surface: moving objects (shadows), changing
    lights, or specular seen from a moving camera; without it A-SVGF runs SVGF's temporal filter."""
    names = list(CHANNELS)
    if contents is None or contents.emission:
        names.append("emission")
    if contents is None or contents.moving_objects or contents.changing_lights or (
            contents.specular and contents.moving_camera):
        names.append("reshade")
    return [n for n in names if n in present]


def step(frame: Frame, state: ASVGFState | None, params: ASVGFParams) -> tuple[Tensor, ASVGFState]:
    """Denoise one frame with A-SVGF (inputs as :func:`..svgf.step.step`, plus ``reshade`` when present).

    Returns (colour (B, 3, H_out, W_out), new :class:`ASVGFState` with ``antilag`` and ``level_count``).
    """
    prep = prepare(frame, params.max_radiance, params.albedo_eps, need_position=frame.camera is not None,
                   specular_in_albedo=params.specular_in_albedo)
    lam_prev = None
    if state is not None and frame.reshade is not None and state.luminance is not None:
        lam_prev = gradient_lambda(frame.reshade, state.luminance.to(prep.cdt), state.prev, params,
                                   params.max_radiance)
    illum, moments, h, antilag, conf = temporal_accumulate(frame, prep, state, params, lam_prev)
    illum, variance = estimate_variance(illum, moments, h, prep.guide, params)
    counts = level_count(illum, variance, prep.guide.hit, params) if params.adaptive_levels else None
    filtered, feedback, stats = adaptive_atrous(illum, variance, prep.guide, params, counts, params.feedback_level)
    out, factor_state = remodulated_output(frame, prep, filtered, state, conf, params)
    store = storer(prep.dtype)
    new_state = ASVGFState(store(feedback), store(moments), store(h),
                           PrevGeometry.of(prep.guide, frame.jitter, frame.camera, store),
                           factors=None if factor_state is None else store(factor_state),
                           luminance=store(luminance(prep.color)),
                           antilag=None if antilag is None else antilag.detach(),
                           level_count=None if counts is None else counts)
    new_state.stats = stats
    return store(out), new_state
