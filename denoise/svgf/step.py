"""SVGF step: reproject -> filter moments -> a-trous -> modulate (Falcor SVGFPass order), then upsample."""

from __future__ import annotations

from torch import Tensor

from rtdenoise.frame import Frame

from ..common.inputs import Prepared, factors_of, output_size, prepare, with_factors
from ..common.precision import storer
from ..common.remodulation import accumulates_at_output, remodulate_upscaled, supersample_factors
from ..common.reproject import PrevGeometry
from ..common.upsample import to_output_size
from .atrous import atrous
from .filter_moments import estimate_variance
from .modulate import modulate
from .params import SVGFParams, SVGFState
from .reproject import temporal_accumulate

CHANNELS = ("color", "albedo", "specular_albedo", "normal", "depth", "position", "motion", "object_id")


def channels(contents, present) -> list[str]:
    """Channels SVGF reads for a sequence with these ``contents`` flags (emission only when the scene has it)."""
    names = list(CHANNELS) + (["emission"] if contents is None or contents.emission else [])
    return [n for n in names if n in present]


def step(frame: Frame, state: SVGFState | None, params: SVGFParams) -> tuple[Tensor, SVGFState]:
    """Denoise one frame with SVGF.

    Args:
        frame: needs ``color``, ``depth``, ``normal``; uses ``albedo``, ``emission``, ``motion``, ``position``,
            ``object_id``, ``jitter``, ``camera`` when present. Tensors (B, C, H, W), any float dtype.
        state: the previous step's state, or None for the first frame (no temporal work).
        params: :class:`SVGFParams`.

    Returns:
        (colour (B, 3, H_out, W_out) in the frame's dtype, new :class:`SVGFState`).
    """
    prep = prepare(frame, params.max_radiance, params.albedo_eps, need_position=frame.camera is not None,
                   specular_in_albedo=params.specular_in_albedo)
    illum, moments, h, _, conf = temporal_accumulate(frame, prep, state, params)
    illum, variance = estimate_variance(illum, moments, h, prep.guide, params)
    filtered, feedback = atrous(illum, variance, prep.guide, params, params.levels, params.feedback_level)
    out, factor_state = remodulated_output(frame, prep, filtered, state, conf, params)
    store = storer(prep.dtype)
    new_state = SVGFState(store(feedback), store(moments), store(h),
                          PrevGeometry.of(prep.guide, frame.jitter, frame.camera, store),
                          None if factor_state is None else store(factor_state))
    return store(out), new_state


def remodulated_output(frame: Frame, prep: Prepared, filtered: Tensor, state, conf: Tensor, params
                       ) -> tuple[Tensor, Tensor | None]:
    """The filtered illumination remodulated at output size, and the factors' new state (None without
    ``supersample_factors``). Upscaling with supersampled factors, they are accumulated at output size
    (:func:`remodulate_upscaled`); otherwise at input size, then the jitter-aware bicubic. Shared with A-SVGF."""
    size = output_size(frame)
    if accumulates_at_output(params, prep.color, size):
        return remodulate_upscaled([filtered], [prep.factor], prep.emission, prep.color, prep.guide.hit,
                                   params.albedo_eps, None if state is None else state.factors, frame.motion, conf,
                                   frame.jitter, size, params.factor_alpha, params.factor_box_sigma)
    factors, factor_state = remodulation_factors(frame, prep, state, conf, params)
    out = modulate(filtered, prep if factors is None else with_factors(prep, factors), params.albedo_eps)
    return to_output_size(out, size, frame.jitter), factor_state


def remodulation_factors(frame: Frame, prep: Prepared, state, conf: Tensor, params
                         ) -> tuple[Tensor | None, Tensor | None]:
    """(albedo/emission to remodulate with, their new state), supersampled over frames; (None, None) without
    ``supersample_factors`` (this frame's, the paper's form). Shared with A-SVGF."""
    if not params.supersample_factors:
        return None, None
    return supersample_factors(factors_of(prep), None if state is None else state.factors, frame.motion, conf,
                               prep.guide.hit, params.factor_alpha, params.factor_box_sigma)
