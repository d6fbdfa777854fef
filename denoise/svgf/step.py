"""SVGF step: demodulate -> reproject -> filter moments -> a-trous -> remodulate (Falcor SVGFPass order; the
remodulation at the output size)."""

from __future__ import annotations

import torch
from torch import Tensor

from rtdenoise.frame import Frame

from ..common.precision import encode_moments, storer
from ..common.checks import check_frame
from ..common.modulation import demodulate, remodulate
from ..common.reproject import PrevGeometry, guard_history
from .atrous import atrous
from .filter_moments import estimate_variance
from .params import SVGFParams, SVGFState
from .reproject import temporal_accumulate

CHANNELS = ("color", "albedo", "specular_albedo", "normal", "depth", "position", "motion", "object_id")


def channels(contents, present) -> list[str]:
    """Channels SVGF reads for a sequence with these ``contents`` flags (emission only when the scene has it)."""
    names = list(CHANNELS) + (["emission"] if contents is None or contents.emission else [])
    return [n for n in names if n in present]


def step(frame: Frame, state: SVGFState | None, params: SVGFParams, branch_free: bool = False
         ) -> tuple[Tensor, SVGFState]:
    """Denoise one frame with SVGF.

    Args:
        frame: needs ``color``, ``depth``, ``normal``; uses ``albedo``, ``emission``, ``motion``, ``position``,
            ``object_id``, ``jitter``, ``camera`` when present. Tensors (B, C, H, W), any float dtype.
        state: the previous step's state, or None for the first frame (no temporal work).
        params: :class:`SVGFParams`.
        branch_free: the form tracing can take (the ONNX export): ``state`` is always given and its ``valid``
            (B, 1, 1, 1) says whether it holds the previous frame; every pass runs, with no host-side test, and
            ``where`` selects the first-frame result where it does not. Same result as the torch path.

    Returns:
        (colour (B, 3, H_out, W_out) in the frame's dtype, new :class:`SVGFState`).
    """
    if not branch_free:
        check_frame(frame, "svgf.step", "depth", "normal")
    demod = demodulate(frame, params.max_radiance, params.albedo_eps, need_position=frame.camera is not None,
                       specular_in_albedo=params.specular_in_albedo)
    state, ok = guard_history(state, frame, branch_free)
    illum, moments, h, _, conf = temporal_accumulate(frame, demod, state, params, history_ok=ok)
    illum, variance = estimate_variance(illum, moments, h, demod.guide, params, branch_free=branch_free)
    filtered, feedback = atrous(illum, variance, demod.guide, params, params.levels, params.feedback_level)
    out, factor_state = remodulate(
        [filtered], [demod.factor], demod.emission, demod.color, demod.guide.hit, params.albedo_eps, frame, params,
        None if state is None else state.factors, conf, ok, demod.guide, None if state is None else state.prev)
    store = storer(demod.dtype)
    new_state = SVGFState(store(feedback), store(encode_moments(moments)), store(h),
                          PrevGeometry.of(demod.guide, frame.jitter, frame.camera, store),
                          None if factor_state is None else store(factor_state),
                          valid=None if ok is None else torch.ones_like(state.valid))
    return store(out), new_state
