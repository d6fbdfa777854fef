"""Numerical stability of every classical denoiser at the extremes, on crops of a real render.

Each case runs every method over several frames and checks numbers: the output is finite (and the state is,
so NaN never enters the history), the right shape, and where a value is implied (black in -> black out), that.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise import METHODS
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.denoise.synthetic import crop
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).parent / "data" / "conformance" / "room_x1"  # bundled copy


pytestmark = pytest.mark.usefixtures("one_thread")


def window(frames, w=12, h=10, x=22, y=28):
    """A w x h window over the sphere, the cube and the floor (hits and background edges)."""
    return [crop(f, x, y, w, h) for f in frames]


def state_tensors(state):
    out = []
    if isinstance(state, torch.Tensor):
        return [state]
    if dataclasses.is_dataclass(state):
        for f in dataclasses.fields(state):
            out += state_tensors(getattr(state, f.name))
    return out


def run(method, frames, params=None):
    with torch.no_grad():
        return Denoiser(method, params)(frames)


def all_finite(outs, state):
    return all(bool(torch.isfinite(o).all()) for o in outs) and all(
        bool(torch.isfinite(t.float()).all()) for t in state_tensors(state))


@pytest.mark.parametrize("method", METHODS)
def test_black_frame_gives_black_output(method, room):
    frames = [dataclasses.replace(f, color=torch.zeros_like(f.color), diffuse=torch.zeros_like(f.diffuse),
                                  specular=torch.zeros_like(f.specular), emission=torch.zeros_like(f.emission),
                                  reshade=torch.zeros_like(f.reshade)) for f in window(room)]
    outs, state = run(method, frames)
    assert all_finite(outs, state)
    assert max(float(o.abs().max()) for o in outs) < 1e-6


@pytest.mark.parametrize("method", METHODS)
def test_zero_albedo_stays_finite_and_keeps_energy(method, room):
    frames = [dataclasses.replace(f, albedo=torch.zeros_like(f.albedo),
                                  specular_albedo=torch.zeros_like(f.specular_albedo)) for f in window(room)]
    outs, state = run(method, frames)
    assert all_finite(outs, state)
    ratio = float(outs[-1].mean() / frames[-1].color.mean())
    assert 0.5 < ratio < 2.0, ratio


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("value", [1e6, 65504.0])
def test_firefly_stays_finite_and_bounded(method, value, room):
    frames = window(room)
    for f in frames:
        for name in ("color", "diffuse", "reshade"):
            t = getattr(f, name).clone()
            t[..., 4, 5] = value
            setattr(f, name, t)
    outs, state = run(method, frames)
    assert all_finite(outs, state)
    assert max(float(o.max()) for o in outs) <= 65504.0 * 1.001


def with_fireflies(frames, value, count, seed=0):
    """``count`` random pixels per frame set to ``value`` in the colour and its diffuse part (and the re-shaded
    sample A-SVGF reads): the 1-spp output near a small bright light, or a renderer's +Inf."""
    g = torch.Generator().manual_seed(seed)
    out = []
    for f in frames:
        h, w = f.color.shape[-2:]
        idx = torch.randperm(h * w, generator=g)[:count]
        changed = {}
        for name in ("color", "diffuse", "reshade"):
            t = getattr(f, name).clone()
            t[..., idx // w, idx % w] = value
            changed[name] = t
        out.append(dataclasses.replace(f, **changed))
    return out


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("value, count", [(1e6, 20), (float("inf"), 8)], ids=["20 at 1e6", "8 at +Inf"])
def test_fireflies_stay_local(method, value, count, room):
    """Fireflies in every frame of the whole conformance room (64x64): on each frame at most 1 % of the pixels
    differ by more than 0.05 (tonemapped) from the same frames without them. Without the firefly clamp SVGF and
    ReLAX changed 80-90 % of the pixels from frame 1 on, the bilateral 18-21 %, A-SVGF up to 68 %."""
    from rtdenoise.metrics import tonemap

    clean, _ = run(method, room)
    dirty, state = run(method, with_fireflies(room, value, count))
    assert all_finite(dirty, state)
    changed = [float(((tonemap(a) - tonemap(b)).abs().amax(1) > 0.05).float().mean()) for a, b in zip(dirty, clean)]
    assert max(changed) <= 0.01, [f"{c:.2%}" for c in changed]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), float("-inf")])
def test_nonfinite_colour_never_enters_history(method, bad, room):
    frames = window(room)
    for f in frames[:2]:
        for name in ("color", "diffuse", "specular", "reshade", "emission"):
            t = getattr(f, name).clone()
            t[..., 2:5, 3:7] = bad
            setattr(f, name, t)
    outs, state = run(method, frames)
    assert all_finite(outs, state)
    assert float(outs[-1].min()) >= 0


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("channel", ["depth", "normal", "position", "motion", "albedo", "roughness"])
def test_nonfinite_gbuffers_give_finite_output_and_history(method, channel, room):
    frames = window(room)
    for k, f in enumerate(frames):
        t = getattr(f, channel).clone()
        t[..., 1:4, 2:6] = (float("nan"), float("inf"), float("-inf"))[k % 3]
        setattr(f, channel, t)
    outs, state = run(method, frames)
    assert all_finite(outs, state)


@pytest.mark.parametrize("method", METHODS)
def test_background_only_frame_is_passed_through(method, room):
    frames = []
    for f in window(room):
        g = dataclasses.replace(f, depth=torch.zeros_like(f.depth), normal=torch.zeros_like(f.normal),
                                position=torch.zeros_like(f.position), albedo=torch.zeros_like(f.albedo))
        frames.append(g)
    outs, state = run(method, frames)
    assert all_finite(outs, state)
    assert max(float((o - f.color).abs().max()) for o, f in zip(outs, frames)) < 1e-6


@pytest.mark.parametrize("motion", [1e4, float("nan")], ids=["offscreen", "nan"])
@pytest.mark.parametrize("method", METHODS)
def test_offscreen_or_nan_motion_means_no_history(method, motion, room):
    """Motion 1e4 px off screen, or NaN on every frame (a file ``validate`` would refuse; the filters treat it as
    unknown, never as 0 motion reading the history of the pixel the sample sits on): each frame is as if it were
    the first (history length 1). ReLAX's specular virtual motion is derived from the cameras, not the motion
    vectors, so it is off here."""
    frames = [dataclasses.replace(f, motion=torch.full_like(f.motion, motion)) for f in window(room)]
    params = None
    if method == "relax":
        from rtdenoise.denoise.relax import Params
        params = Params(virtual_motion=False)
    outs, state = run(method, frames, params)
    assert all_finite(outs, state)
    alone, _ = run(method, frames[-1:], params)
    assert float((outs[-1] - alone[-1]).abs().max()) < 1e-5


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("size", [(1, 1), (2, 3), (7, 5)])
def test_tiny_and_odd_sizes(method, size, room):
    w, h = size
    frames = window(room, w, h, x=30, y=33)
    outs, state = run(method, frames)
    assert all_finite(outs, state)
    assert all(o.shape == (1, 3, h, w) for o in outs)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("dtype", [torch.float16, torch.bfloat16])
def test_16bit_frames_are_finite_and_close_to_float32(method, dtype, room):
    frames = window(room)
    ref, _ = run(method, frames)
    outs, state = run(method, [f.to(dtype=dtype) for f in frames])
    assert all(o.dtype == dtype for o in outs)
    assert all_finite(outs, state)
    tm = lambda x: x.float().clamp_min(0) / (1 + x.float().clamp_min(0))
    err = float(((tm(outs[-1]) - tm(ref[-1])) ** 2).mean())
    psnr = -10 * torch.log10(torch.tensor(err + 1e-12))
    assert psnr > 30, f"{method} {dtype}: {float(psnr):.1f} dB against float32"


@pytest.mark.parametrize("upscaled", [False, True], ids=["1x", "2x"])
@pytest.mark.parametrize("method", METHODS)
def test_thousand_static_frames_do_not_drift(method, room, upscaled):
    """1000 frames of a static 8x8 view (reference colour times a fresh uniform(0, 2) gain each frame): the
    output settles (mean of frames 900-999 within 3 % of frames 400-499 and within 5 % of the input mean) and
    the history stays bounded (length <= its cap, moments finite and below the brightest input squared). 2x:
    the same view upscaled to 16x16 (the temporal filters' factors then accumulate at output size)."""
    seq = Sequence(ROOM)
    ref = seq.reference(0, channels=("color", "diffuse", "specular"))
    f0 = dataclasses.replace(room[0], color=ref.color, diffuse=ref.diffuse, specular=ref.specular,
                             motion=torch.zeros_like(room[0].motion))
    base = crop(f0, 28, 32, 8, 8)
    base.camera = None
    base.extras = {"output_size": (16, 16)} if upscaled else {}
    d = Denoiser(method)
    g = torch.Generator().manual_seed(1)
    state, prev, means, acc = None, base.color, [], 0.0
    with torch.no_grad():
        for t in range(1000):
            gain = 2 * torch.rand(1, 1, 8, 8, generator=g)
            f = dataclasses.replace(base, index=t, color=base.color * gain, diffuse=base.diffuse * gain,
                                    specular=base.specular * gain, reshade=prev)
            prev = f.color
            acc += float(f.color.mean())
            out, state = d.step(f, state)
            means.append(float(out.mean()))
    assert all_finite([out], state)
    late, mid = sum(means[900:]) / 100, sum(means[400:500]) / 100
    assert abs(late / mid - 1) < 0.03, (late, mid)
    assert abs(late / (acc / 1000) - 1) < 0.05, (late, acc / 1000)
    cap = {"svgf": 32, "asvgf": 32, "relax": 30}.get(method)
    peak = float(base.color.max() * 2) / 1e-3  # demodulated by at least the albedo floor
    for t in state_tensors(state):
        assert float(t.float().abs().max()) <= max(peak ** 2, 1e4)
    if cap is not None:
        hist = state.history if hasattr(state, "history") else state.diffuse[:, 8:9]
        assert float(hist.max()) <= cap
    if upscaled:
        assert out.shape[-2:] == (16, 16)
        if cap is not None:
            assert state.factors.shape[-2:] == (16, 16) and float(state.factors[:, -1].max()) <= 1025
