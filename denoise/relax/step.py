"""ReLAX step (NRD order): hit-distance reconstruction, firefly clamp, pre-pass, temporal accumulation, history
fix, history clamping and antilag, anti-firefly, a-trous, remodulation; per signal (diffuse, and specular when the
scene has it). The firefly clamp reads the reprojected histories, so they are read before the pre-pass."""

from __future__ import annotations

import dataclasses

import torch
from torch import Tensor

from rtdenoise.frame import Frame

from ..asvgf.gradients import GradientChain, forward_gradient_lambda
from ..common.precision import storer
from ..common.checks import check_frame
from ..common.firefly import clamp_fireflies, history_bound
from ..common.inputs import samples_per_pixel
from ..common.modulation import remodulate
from ..common.reproject import PrevGeometry, guard_history
from ..common.state import select_history
from .anti_firefly import anti_firefly
from .atrous import relax_atrous, variance_of, young_spatial_mean
from .demodulate import DEMOD_EPS, Signals, demodulate_signals
from .history_clamp import history_clamp
from .history_fix import history_fix
from .pack import fast, history, moments, slow, stored
from .params import RelaxParams, RelaxState, pixel_radius
from .prepass import prepass
from .temporal import fresh, reproject_histories, temporal

BASE = ("color", "albedo", "specular_albedo", "normal", "depth", "position", "motion", "roughness", "diffuse",
        "diffuse_hitdist")
SPECULAR = ("specular", "specular_hitdist")


def channels(contents, present) -> list[str]:
    """Specular inputs only when ``contents.specular``; emission only when ``contents.emission``."""
    names = list(BASE)
    if contents is None or contents.specular:
        names += SPECULAR
    else:
        names.remove("diffuse")  # colour - emission is the whole (diffuse) signal
    if contents is None or contents.emission:
        names += ["emission", "object_id"]  # object_id: the emission history's per-surface read
    if contents is None or contents.moving_objects or contents.changing_lights or (
            contents.specular and contents.moving_camera):
        names.append("gradient_samples")  # the history confidence (as A-SVGF's gradients: where shading can change)
    return [n for n in names if n in present]


def step(frame: Frame, state: RelaxState | None, params: RelaxParams, branch_free: bool = False
         ) -> tuple[Tensor, RelaxState]:
    """Denoise one frame with ReLAX.

    Args:
        frame: needs ``color``, ``depth``, ``normal``, ``position``; uses ``diffuse``/``specular`` (the split),
            their hit distances, ``albedo``, ``specular_albedo``, ``roughness``, ``emission``, ``motion``,
            ``camera`` (virtual motion, frustum size), ``jitter`` when present. (B, C, H, W), any float dtype.
        state: previous :class:`RelaxState` or None (first frame: no temporal work).
        branch_free: the form tracing can take (the ONNX export): ``state`` always given, its ``valid`` says
            whether it holds the previous frame; no pass is skipped on a host-side test, and the first frame's
            histories are selected with ``where`` where it does not. Same result as the torch path.

    Returns:
        (colour (B, 3, H_out, W_out) in the frame's dtype, new state).
    """
    if not branch_free:
        check_frame(frame, "relax.step", "depth", "normal", "position")
    s = demodulate_signals(frame, params.max_radiance, params.nrd_factors, params.factor_presence)
    state, ok = guard_history(state, frame, branch_free)
    histories = None if state is None else reproject_histories(frame, s, state, params)
    s = clamp_signal_fireflies(s, histories, params, ok, samples_per_pixel(frame))
    diff, spec = prepass_signals(frame, s, params)
    d_pack, s_pack = temporal(diff, spec, histories, params, history_confidence(frame, s, state, params))
    if ok is not None:
        d_pack = select_history(ok, d_pack, fresh(diff))
        s_pack = None if s_pack is None else select_history(ok, s_pack, fresh(spec))
    return filter_and_remodulate(frame, s, d_pack, s_pack, params, None if state is None else state.factors, ok,
                                 (diff, spec), None if state is None else state.prev)


def history_confidence(frame: Frame, s: Signals, state, params: RelaxParams) -> Tensor | None:
    """1 - lambda of A-SVGF's temporal-gradient chain from this frame's ``gradient_samples`` (denoise/asvgf/
    gradients.py: shading change of the same surface point, on this frame's grid), NRD's history confidence; None
    without them (or ``history_confidence`` off, or a first frame)."""
    if state is None or frame.gradient_samples is None or not params.history_confidence:
        return None
    chain = GradientChain(int(params.gradient_iterations), params.gradient_sigma_n, params.gradient_tolerance,
                          bool(params.lambda_max_3x3))
    lam = forward_gradient_lambda(frame.gradient_samples, s.guide, chain, params.max_radiance)
    return 1 - lam


def clamp_signal_fireflies(s: Signals, histories, params: RelaxParams, history_ok: Tensor | None,
                           spp: float = 1.0) -> Signals:
    """The firefly clamp (denoise/common/firefly.py) on both signals before the pre-pass spreads them: a sample
    above ``firefly_ratio`` x ``spp`` (the declared samples per pixel) x its neighbourhood and its own history's
    mean + ``firefly_sigma`` std."""
    def floor(pack: Tensor | None, confidence: Tensor | None) -> Tensor | None:
        if pack is None:
            return None
        f = history_bound(moments(pack), confidence, params.firefly_sigma)
        return f if history_ok is None else torch.where(history_ok, f, torch.zeros_like(f))

    dh, dc, sh, sc = histories if histories is not None else (None, None, None, None)
    hit, ratio = s.guide.hit, params.firefly_ratio * spp
    window = params.firefly_keep_window
    diffuse = clamp_fireflies(s.diffuse, hit, ratio, floor(dh, dc), window)
    specular = None if s.specular is None else clamp_fireflies(s.specular, hit, ratio, floor(sh, sc), window)
    return dataclasses.replace(s, diffuse=diffuse, specular=specular)


def prepass_signals(frame: Frame, s: Signals, params: RelaxParams) -> tuple[Tensor, Tensor | None]:
    """Pass 1 on the diffuse and (when present) specular signal."""
    g = s.guide
    fov = frame.camera.fov_x if frame.camera is not None else None
    height = s.diffuse.shape[-2]
    diff = prepass(s.diffuse, s.diffuse_hitdist, g, None, pixel_radius(params.prepass_radius_diffuse, params, height),
                   params, fov, frame.index)
    spec = None
    if s.specular is not None:
        spec = prepass(s.specular, s.specular_hitdist, g, g.roughness,
                       pixel_radius(params.prepass_radius_specular, params, height), params, fov,
                       frame.index)
    return diff, spec


def filter_and_remodulate(frame: Frame, s: Signals, d_pack: Tensor, s_pack: Tensor | None, params: RelaxParams,
                          prev_factors: Tensor | None = None, history_ok: Tensor | None = None,
                          inputs: tuple[Tensor, Tensor | None] | None = None,
                          prev_geometry: PrevGeometry | None = None) -> tuple[Tensor, RelaxState]:
    """Everything after the temporal pass: history fix, clamp and antilag, anti-firefly, a-trous, remodulation,
    new state.

    ``inputs``: this frame's (diffuse, specular) input to the temporal pass, the antilag's reference (None: the
    packed histories' fast colour, i.e. a first frame).

    ``prev_geometry``: the previous state's geometry (the emission history's per-surface read; None: none).

    ``prev_factors``: the previous state's supersampled factors (None: start them afresh). They follow the diffuse
    history's reprojection (the factors are surface quantities, carried by surface motion).

    ``history_ok`` (B, 1, 1, 1) bool: the branch-free form (:func:`step`): none of the passes is skipped on a
    host-side "no young pixel" test (same result)."""
    g = s.guide
    branch_free = history_ok is not None
    outs = []
    inputs = inputs if inputs is not None else (None, None)
    for pack, noisy, specular, phi in ((d_pack, inputs[0], False, params.phi_luminance_diffuse),
                                       (s_pack, inputs[1], True, params.phi_luminance_specular)):
        if pack is None:
            outs.append(None)
            continue
        noisy = fast(pack) if noisy is None else noisy
        pack = history_fix(pack, g, g.roughness if specular else None, params, branch_free)
        pack = history_clamp(pack, noisy, g.hit, params, specular)
        sig = slow(pack)
        if params.anti_firefly:
            sig = anti_firefly(sig, g.hit)
        var = variance_of(pack, sig, g.hit, branch_free, params.variance_of_mean)
        if params.young_spatial_frames > 0:
            sig = young_spatial_mean(sig, pack, g, params, branch_free)
        outs.append((pack, relax_atrous(sig, var, g, g.roughness, phi, params, specular)))
    (d_pack, d_out), spec_res = outs[0], outs[1]
    s_out = None if spec_res is None else spec_res[1]
    # the reprojection confidence from the diffuse history length: h = conf (h_prev + 1) + (1 - conf), h_prev >= 1
    confidence = (history(d_pack) - 1).clamp(0, 1)
    filtered, factors = [d_out], [s.diffuse_factor]
    if s_out is not None:
        filtered, factors = filtered + [s_out], factors + [s.specular_factor]
    out, factor_state = remodulate(filtered, factors, s.emission, s.color, g.hit, DEMOD_EPS, frame, params,
                                   prev_factors, confidence, history_ok, g, prev_geometry, s.presence)
    store = storer(s.dtype)
    # the history fed back is the clamped temporal result, not the a-trous output (NRD)
    new_state = RelaxState(store(stored(d_pack)), None if spec_res is None else store(stored(spec_res[0])),
                           PrevGeometry.of(g, frame.jitter, frame.camera, store),
                           None if factor_state is None else store(factor_state),
                           None if history_ok is None else torch.ones_like(history_ok, dtype=s.dtype))
    return store(out), new_state
