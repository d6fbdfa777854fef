"""Differentiability of every classical denoiser (what tuning differentiates through): float64 gradcheck on tiny real
crops, finite gradients at the extreme inputs, gradients reaching every knob, and BPTT through T frames."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise import METHODS, method as method_module
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.denoise.synthetic import crop, without_camera
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).parent / "data" / "conformance" / "room_x1"  # bundled copy


pytestmark = pytest.mark.usefixtures("one_thread")


def tiny(frames, w=5, h=4, x=28, y=33, dtype=torch.float64):
    """A w x h crop over the sphere's edge and the floor, without camera (a crop's grid does not fit it)."""
    return [without_camera(crop(f, x, y, w, h)).to(dtype=dtype) for f in frames]


# settings that make every step smooth in the knobs: soft reprojection tests, fixed level counts
SMOOTH = {"svgf": {"temperature": 0.5}, "asvgf": {"temperature": 0.5, "adaptive_levels": False},
          "relax": {"temperature": 0.5}, "bilateral": {}}


def run_with(method, frames, knobs: dict, settings: dict):
    impl = method_module(method)
    p = impl.Params(**settings)
    p = dataclasses.replace(p, **knobs)
    out, state = None, None
    outs = []
    for f in frames:
        out, state = impl.step(f, state, p)
        outs.append(out)
    return outs


@pytest.mark.parametrize("method", METHODS)
def test_gradcheck_float64_on_a_real_crop(method, room):
    impl = method_module(method)
    frames = tiny(room[:2])
    names = impl.Params.knob_names()
    base = impl.Params()
    x0 = [getattr(base, n).detach().double().clone().requires_grad_(True) for n in names]

    def f(*xs):
        return run_with(method, frames, dict(zip(names, xs)), SMOOTH[method])[-1]

    assert torch.autograd.gradcheck(f, x0, eps=1e-6, atol=1e-5, rtol=1e-3, fast_mode=True)


def extreme_frames(frames):
    out = []
    for k, f in enumerate(frames):
        g = dataclasses.replace(f)
        for name in ("color", "diffuse", "specular", "reshade"):
            t = getattr(g, name).clone()
            t[..., 0, 0] = float("nan")
            t[..., 1, 1] = float("inf")
            t[..., 2, 2] = 1e6
            t[..., 3, :] = 0.0
            setattr(g, name, t)
        a = g.albedo.clone()
        a[..., :, 0] = 0.0
        g.albedo = a
        n = g.normal.clone()
        n[..., 0, 3] = float("nan")
        g.normal = n
        d = g.depth.clone()
        d[..., 3, 4] = float("inf")
        g.depth = d
        out.append(g)
    return out


@pytest.mark.parametrize("method", METHODS)
def test_gradients_are_finite_at_extreme_inputs(method, room):
    frames = extreme_frames(tiny(room[:3], w=6, h=5, dtype=torch.float32))
    d = Denoiser(method, method_module(method).Params(**SMOOTH[method]))
    outs, _ = d(frames)
    loss = sum(o.mean() for o in outs)
    loss.backward()
    bad = [k for k, p in d.knobs.items() if p.grad is None or not bool(torch.isfinite(p.grad).all())]
    assert not bad, f"{method}: non-finite or missing gradients for {bad}"


@pytest.mark.parametrize("method", METHODS)
def test_gradients_reach_every_knob(method, room):
    """A loss against the reference on 3 real frames (16x16 crop) gives every knob a nonzero gradient."""
    seq = Sequence(ROOM)
    frames = tiny(room[:3], w=16, h=16, x=20, y=26, dtype=torch.float32)
    refs = [seq.reference(i).color[..., 26:42, 20:36] for i in range(3)]
    # knob values where each one is active on a 3-frame crop: alpha_min above 1/h (it is max(alpha_min, 1/h);
    # factor_alpha likewise),
    # soft tests wide enough that the tolerances are not saturated, a tolerance off the clamp's kink at 0,
    # a fast history shorter than the slow one (else the clamp box always holds the slow history), and for
    # ReLAX's roughness weight, which acts only between taps of different roughness that the plane and lobe
    # weights let mix, a wider lobe and plane tolerance (at the defaults its gradient was 4e-25 by the luck of
    # the prepass taps' rotation, then exactly 0 under another rotation hash); ReLAX's clamp and antilag skip
    # pixels the history fix rebuilt (h <= history_fix_frames, all of them in 3 frames: the fix is off here) and
    # its reset acts only where the slow history leaves the input's 5x5 mean by more than the sigma tolerances;
    # the firefly clamp's history bound acts only where it is above the neighbourhood's bound and a sample above
    # both (a tight neighbourhood ratio and a history bound of mean + 0.5 std)
    settings = {"svgf": {"temperature": 8.0}, "asvgf": {"temperature": 8.0, "adaptive_levels": False},
                "relax": {"temperature": 8.0, "fast_history_frames": 1, "history_fix_frames": 0},
                "bilateral": {}}[method]
    firefly = {"firefly_ratio": 1.0, "firefly_sigma": 0.5}
    knobs = {"svgf": {"alpha_color": 0.6, "alpha_moments": 0.6, "factor_alpha": 0.6, **firefly},
             "relax": {"lobe_angle_fraction": 0.9, "depth_threshold": 0.03, "factor_alpha": 0.6,
                       "antilag_spatial_sigma_scale": 0.5, "antilag_temporal_sigma_scale": 0.1, **firefly},
             "asvgf": {"alpha_color": 0.6, "alpha_moments": 0.6, "gradient_tolerance": 0.01, "factor_alpha": 0.6,
                       **firefly},
             "bilateral": {"sigma_albedo": 0.5}}[method]
    params = method_module(method).Params(**settings)
    params = dataclasses.replace(params, **{k: torch.tensor(v) for k, v in knobs.items()})
    d = Denoiser(method, params)
    outs, _ = d(frames)
    tm = lambda x: x / (1 + x)
    loss = sum(((tm(o) - tm(r)) ** 2).mean() for o, r in zip(outs, refs))
    loss.backward()
    zero = [k for k, p in d.knobs.items() if p.grad is None or float(p.grad.abs()) == 0.0]
    assert not zero, f"{method}: no gradient reaches {zero}"


@pytest.mark.parametrize("method", [m for m in METHODS if m != "bilateral"])
def test_bptt_through_four_frames(method, room):
    """The last frame's loss reaches the temporal knobs through the history of the 3 frames before it, and
    truncating the history (detach every frame) changes that gradient."""
    seq = Sequence(ROOM)
    frames = tiny(room, w=12, h=12, x=22, y=28, dtype=torch.float32)
    ref = seq.reference(3).color[..., 28:40, 22:34]
    knob = {"svgf": "alpha_color", "asvgf": "alpha_color", "relax": "clamp_sigma_scale"}[method]
    grads = []
    # ReLAX: no history fix, whose young pixels (h <= 3: frames 0-2) skip the clamp, so it acts before frame 3
    settings = dict(SMOOTH[method], **({"fast_history_frames": 1, "history_fix_frames": 0} if method == "relax"
                                       else {}))
    for detach in (None, 1):
        params = method_module(method).Params(**settings)
        if method != "relax":
            params = dataclasses.replace(params, alpha_color=torch.tensor(0.6))  # active: above 1/h
        d = Denoiser(method, params)
        outs, _ = d(frames, detach_every=detach)
        ((outs[-1] / (1 + outs[-1]) - ref / (1 + ref)) ** 2).mean().backward()
        g = d.knobs[knob].grad
        assert g is not None and bool(torch.isfinite(g).all())
        grads.append(float(g))
    assert grads[0] != 0.0
    assert abs(grads[0] - grads[1]) > 1e-6 * abs(grads[0]), f"{method}: {knob} gradient {grads}"
