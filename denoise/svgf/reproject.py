"""SVGF pass 1 (Falcor SVGFReproject): reproject the history and integrate colour and moments temporally."""

from __future__ import annotations

import torch
from torch import Tensor

from rtdenoise.frame import Frame

from ..common.color import lerp, luminance
from ..common.firefly import clamp_fireflies, history_bound
from ..common.inputs import samples_per_pixel
from ..common.modulation import Demodulated
from ..common.precision import decode_moments
from ..common.reproject import ReprojectConfig, history_coords, previous_coords, reproject
from ..common.state import select_history


def reproject_config(params) -> ReprojectConfig:
    return ReprojectConfig(params.depth_tolerance, params.normal_tolerance, params.temperature,
                           params.use_object_id, params.fallback_3x3)


def sample_moments(illumination: Tensor) -> Tensor:
    """(L, L^2) of the new sample's luminance (pitfalls: from the new sample, not the history; L^2 not L)."""
    lum = luminance(illumination)
    return torch.cat([lum, lum * lum], 1)


def reproject_history(frame: Frame, demod: Demodulated, state, params, extra: Tensor | None = None
                      ) -> tuple[Tensor, Tensor]:
    """The previous (illumination 3, moments 2, history length 1[, extra]) read at this frame's pixels, and their
    confidence. ``extra`` are more previous-frame channels to carry along (A-SVGF's lambda). The geometry tests
    read at the jittered sample, the history at the pixel centre + motion (``history_at_sample``: at the sample
    too; denoise/common/reproject.py)."""
    dtype = demod.compute_dtype
    parts = [state.illumination.to(dtype), decode_moments(state.moments.to(dtype)), state.history.to(dtype)]
    packed = torch.cat(parts + ([extra.to(dtype)] if extra is not None else []), 1)
    motion = frame.motion if frame.motion is not None else torch.zeros_like(demod.color[:, :2])
    coords = previous_coords(motion, frame.jitter, state.prev.jitter).to(dtype)
    at = None if params.history_at_sample else history_coords(motion).to(dtype)
    return reproject(coords, demod.guide, state.prev, packed, reproject_config(params), at)


def temporal_accumulate(frame: Frame, demod: Demodulated, state, params, antilag_prev: Tensor | None = None,
                        history_ok: Tensor | None = None, antilag_here: Tensor | None = None
                        ) -> tuple[Tensor, Tensor, Tensor, Tensor | None, Tensor]:
    """Exponential moving average of illumination and moments with SVGF's history-length schedule.

    The new sample first passes the firefly clamp (denoise/common/firefly.py): its luminance at most
    ``firefly_ratio`` x the declared spp x its neighbourhood's third brightest, or its reprojected history's mean + ``firefly_sigma``
    std where that is higher. h = min(max_history, h_prev + 1), 1 after a reset; alpha = max(alpha_min, 1 / h) for
    colour (alpha_min 0.05)
    and moments (0.2) (Falcor). ``antilag_prev`` (A-SVGF's lambda in [0, 1], (B, 1, H, W) on the *previous*
    frame's pixel grid, where the gradients were shaded) is reprojected with the history; ``antilag_here`` (the
    forward-projected gradients' lambda, already on this frame's grid) is used as it is. Lambda shrinks the history
    to h_prev (1 - lambda)^10 and raises alpha to (1 - lambda) alpha + lambda (Q2RTX asvgf_temporal).

    Returns: (integrated illumination (B, 3, H, W), moments (B, 2, H, W), history length (B, 1, H, W),
    lambda at this frame's pixels (B, 1, H, W) or None, reprojection confidence (B, 1, H, W): 0 on the first
    frame). ``history_ok`` (B, 1, 1, 1) bool, the branch-free form: the first frame's values where it is False.
    """
    hit = demod.guide.hit
    one = torch.ones_like(hit)  # (B, 1, H, W) with the strides of a fresh tensor: a compiled step sees one layout
    ratio = params.firefly_ratio * samples_per_pixel(frame)  # a converged render's detail is not a firefly
    if state is None:  # first frame: no temporal work at all (the firefly clamp on the neighbourhood alone)
        sample = clamp_fireflies(demod.illumination, hit, ratio, keep_window=params.firefly_keep_window)
        return sample, sample_moments(sample), one, None, torch.zeros_like(one)
    hist, conf = reproject_history(frame, demod, state, params, antilag_prev)
    # the packed history of reproject_history: illumination 3, moments 2, history length 1[, lambda 1]
    prev_illum, prev_moments, prev_h, prev_antilag = hist.split([3, 2, 1, 1], 1) if antilag_prev is not None else (
        *hist.split([3, 2, 1], 1), None)
    # the firefly clamp before anything enters the history: a sample above its neighbourhood and its own past
    floor = history_bound(prev_moments, conf, params.firefly_sigma)
    if history_ok is not None:
        floor = torch.where(history_ok, floor, torch.zeros_like(floor))  # then the first frame's clamp exactly
    sample = clamp_fireflies(demod.illumination, hit, ratio, floor, params.firefly_keep_window)
    cur_m = sample_moments(sample)
    h_prev = prev_h.clamp_min(0)
    antilag = None
    if antilag_prev is not None or antilag_here is not None:
        antilag = (prev_antilag if antilag_here is None else antilag_here.to(h_prev.dtype)).clamp(0, 1) * conf
        h_prev = h_prev * (1 - antilag) ** params.history_shrink_power
    h = conf * torch.clamp(h_prev + 1, max=float(params.max_history)) + (1 - conf) * one
    a_c = torch.maximum(1 / h, params.alpha_color * one)
    a_m = torch.maximum(1 / h, params.alpha_moments * one)
    if antilag is not None:
        a_c = lerp(a_c, one, antilag)
        a_m = lerp(a_m, one, antilag)
    # where conf = 0, h = 1 and alpha = 1: the history (zeroed by reproject) is not mixed in at all
    illum = lerp(prev_illum, sample, a_c)
    moments = lerp(prev_moments, cur_m, a_m)
    if history_ok is not None:
        ok = history_ok
        illum, moments = select_history(ok, illum, sample), select_history(ok, moments, cur_m)
        h, conf = select_history(ok, h, one), select_history(ok, conf, torch.zeros_like(conf))
    return illum, moments, h, antilag, conf
