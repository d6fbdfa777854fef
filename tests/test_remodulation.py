"""Supersampled remodulation factors (denoise/common/modulation.py), on the conformance room (real renders).

- over the room's jittered frames the temporal methods get closer to the 256-spp reference with them than without;
- an emitter that switches off is dark in the very next frame (no ghost), an unchanged view is a fixed point;
- where the filter's reprojection rejects the history (or the view moves off screen) the factors start afresh;
- NaN and Inf in albedo and emission never reach the factors' state (they are sanitised before it);
- upscaling (room_x2, 32x32 -> 64x64), the factors accumulated at output size: closer to the reference in every
  frame than at input size; a fixed jitter over an unchanged view is a fixed point; a switched-off emitter is dark
  at once; a rejected history starts afresh from this frame's samples.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise.common.modulation import reconstruct_at_output, remodulate_at_output, supersample_factors
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.metrics import psnr
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).parent / "data" / "conformance" / "room_x1"
ROOM_X2 = ROOM.parent / "room_x2"
TEMPORAL = ("svgf", "asvgf", "relax")

pytestmark = pytest.mark.usefixtures("one_thread")


@pytest.fixture(scope="module")
def seq():
    return Sequence(ROOM)


def outputs(seq, method, supersample):
    d = Denoiser(method, Denoiser(method).impl.Params(supersample_factors=supersample))
    return [o for _, o, _ in d.run_sequence(seq)]


@pytest.mark.parametrize("method", TEMPORAL)
def test_supersampled_factors_bring_the_output_closer_to_the_reference(method, seq):
    """Frame 0 is the same either way (one sample of the factors); from frame 1 on the jittered samples of the
    checker floor's and the sphere's edges average towards the reference's pixel-area values."""
    on, off = outputs(seq, method, True), outputs(seq, method, False)
    refs = [seq.reference(i).color for i in range(len(seq))]
    assert torch.equal(on[0], off[0])
    gains = [float(psnr(a, r)) - float(psnr(b, r)) for a, b, r in zip(on[1:], off[1:], refs[1:])]
    assert min(gains) > 0.0 and sum(gains) / len(gains) > 0.3, f"{method}: PSNR gain per frame {gains}"


def frame_pair(seq, method):
    d = Denoiser(method)
    f = seq.frame(0, channels=d.channels(seq))
    f.extras = {}
    return d, dataclasses.replace(f, motion=torch.zeros_like(f.motion))


@pytest.mark.parametrize("method", TEMPORAL)
def test_an_unchanged_view_is_a_fixed_point_and_a_switched_off_emitter_goes_dark_at_once(method, seq):
    d, f = frame_pair(seq, method)
    # the room's light is out of view: make a 12x12 patch of its back wall an emitter (radiance 5)
    lit = torch.zeros_like(f.emission)
    lit[..., 20:32, 26:38] = 5.0 * (f.depth[..., 20:32, 26:38] > 0)
    f = dataclasses.replace(f, emission=f.emission + lit, color=f.color + lit)
    assert float(lit.sum()) > 0
    state = None
    with torch.no_grad():
        for i in range(5):
            _, state = d.step(dataclasses.replace(f, index=i), state)
        fac = state.factors[:, :-1]
        cur = torch.cat([t for t in state_factors_now(method, f)], 1)
        assert float((fac - cur).abs().max()) < 1e-5, "a static view's factors drifted from its own"
        dark = dataclasses.replace(f, index=5, emission=torch.zeros_like(f.emission),
                                   color=(f.color - f.emission).clamp_min(0))
        _, state = d.step(dark, state)
    emission = state.factors[:, -4:-1]
    # 5 -> the clamp box's floor (sigma >= 1e-6, denoise/common/taps.py)
    assert float(emission[..., 20:32, 26:38].abs().max()) < 1e-5, (
        f"{method}: the switched-off light still glows in its factors")


def state_factors_now(method, f):
    """This frame's own factors, packed as the method packs them (ReLAX's with ``factor_presence``: a lobe the
    surface lacks takes the factor of the 3x3 samples that have it, denoise/common/modulation.py ``fill_absent``)."""
    from rtdenoise.denoise.common.modulation import demodulate
    from rtdenoise.denoise.relax.demodulate import demodulate_signals

    if method == "relax":
        s = demodulate_signals(f, 65504.0, factor_presence=True)
        return [torch.cat([t for t in (s.diffuse_factor, s.specular_factor, s.emission) if t is not None], 1)]
    d = demodulate(f, 65504.0, 1e-3, specular_in_albedo=True)
    return [d.factor if d.emission is None else torch.cat([d.factor, d.emission], 1)]


def test_rejected_or_off_screen_history_starts_afresh(seq):
    f = seq.frame(1)
    hit = (f.depth > 0).float()
    cur = torch.cat([f.albedo, f.emission], 1)
    prev = torch.cat([torch.rand_like(cur), torch.full_like(hit, 7.0)], 1)
    # the filter's reprojection rejected every pixel: this frame's factors, count 1
    out, st = supersample_factors(cur, prev, f.motion, torch.zeros_like(hit), hit, 0.1, 1.0)
    assert torch.allclose(out, cur, atol=1e-6) and torch.equal(st[:, -1:], torch.ones_like(hit))
    # the whole view moved off screen: the same
    far = torch.full_like(f.motion, 1e3)
    out, _ = supersample_factors(cur, prev, far, torch.ones_like(hit), hit, 0.1, 1.0)
    assert torch.allclose(out, cur, atol=1e-6)
    # a kept history is blended in with weight 1 - max(alpha, 1 / (count + 1)) = 7/8 here
    out, st = supersample_factors(cur, prev, torch.zeros_like(f.motion), torch.ones_like(hit), hit, 0.1, float("inf"))
    on = hit.bool().expand_as(cur)
    assert torch.allclose(out[on], (prev[:, :-1] + (cur - prev[:, :-1]) / 8)[on], atol=1e-5)
    assert torch.allclose(st[:, -1:][hit.bool()], torch.full_like(hit, 8.0)[hit.bool()])


@pytest.mark.parametrize("room", ["room_x1", "room_x2"])
@pytest.mark.parametrize("method", TEMPORAL)
def test_supersampled_state_stays_finite_with_nan_and_inf_in_the_factors(method, room):
    d = Denoiser(method)
    seq = Sequence(ROOM.parent / room)
    state = None
    with torch.no_grad():
        for i in range(3):
            f = seq.frame(i, channels=d.channels(seq), finite_gbuffers=False)
            f.extras = seq.frame_extras()
            f.albedo[..., :5, :5] = float("nan")
            f.emission[..., 10:15, :5] = float("inf")
            out, state = d.step(f, state)
            assert torch.isfinite(out).all() and torch.isfinite(state.factors).all()


@pytest.fixture(scope="module")
def seq_x2():
    return Sequence(ROOM_X2)


@pytest.mark.parametrize("method", TEMPORAL)
def test_factors_at_output_size_bring_the_upscaled_output_closer_to_the_reference(method, seq_x2):
    """At 2x the factors accumulated at input size converge to the input pixel's footprint; at output size each
    output pixel gathers its own over the jitter sequence: better on every frame with a history. The first frame
    has nothing accumulated: the TAAU reconstruction of one frame's factors against the deringed bicubic of the
    remodulated colour, within 0.15 dB of each other (measured -0.10)."""
    refs = [seq_x2.reference(i).color for i in range(len(seq_x2))]
    got = {}
    for at_output in (True, False):
        d = Denoiser(method, Denoiser(method).impl.Params(factors_at_output=at_output))
        got[at_output] = [float(psnr(o, r)) for (_, o, _), r in zip(d.run_sequence(seq_x2), refs)]
    gains = [a - b for a, b in zip(got[True], got[False])]
    later = gains[1:]
    assert gains[0] > -0.15 and min(later) > 0.0 and sum(later) / len(later) > 0.15, f"{method}: gain per frame {gains}"


def upscaled_frame(seq_x2, method):
    d = Denoiser(method)
    f = seq_x2.frame(0, channels=d.channels(seq_x2))
    f.extras = seq_x2.frame_extras()
    return d, dataclasses.replace(f, motion=torch.zeros_like(f.motion))


@pytest.mark.parametrize("method", TEMPORAL)
def test_upscaled_factors_of_an_unchanged_view_are_a_fixed_point_and_an_emitter_goes_dark_at_once(method, seq_x2):
    d, f = upscaled_frame(seq_x2, method)
    lit = torch.zeros_like(f.emission)  # a 6x6 (input) patch of the back wall made an emitter (radiance 5)
    lit[..., 10:16, 13:19] = 5.0 * (f.depth[..., 10:16, 13:19] > 0)
    f = dataclasses.replace(f, emission=f.emission + lit, color=f.color + lit)
    assert float(lit.sum()) > 0
    state, factors = None, []
    with torch.no_grad():
        for i in range(5):  # the same jitter every frame: the same samples, so nothing to accumulate
            _, state = d.step(dataclasses.replace(f, index=i), state)
            factors.append(state.factors[:, :-1])
        assert state.factors.shape[-2:] == (64, 64), "the factors are not kept at output size"
        assert float((factors[-1] - factors[0]).abs().max()) < 1e-5, "an unchanged view's factors drifted"
        dark = dataclasses.replace(f, index=5, emission=torch.zeros_like(f.emission),
                                   color=(f.color - f.emission).clamp_min(0))
        _, state = d.step(dark, state)
    emission = state.factors[:, -4:-1]  # the additive factor: emission on surfaces
    assert float(emission[..., 22:30, 28:36].abs().max()) < 1e-5, (
        f"{method}: the switched-off light still glows in its factors")


def test_upscaled_factors_start_afresh_where_the_history_is_rejected(seq_x2):
    f = seq_x2.frame(1)
    hit = (f.depth > 0).float()
    illum = torch.full_like(f.color, 0.5)
    prev = torch.cat([torch.rand(1, 6, 64, 64), torch.full((1, 1, 64, 64), 7.0)], 1)
    args = ([illum], [f.albedo], f.emission, f.color, hit, 1e-3)
    out, st = remodulate_at_output(*args, prev, f.motion, torch.zeros_like(hit), f.jitter, (64, 64), 0.1, 1.0)
    cur = torch.cat([torch.where(hit > 0, f.albedo.clamp_min(1e-3), 0 * f.albedo),
                     torch.where(hit > 0, f.emission, f.color)], 1)
    now, weight, _ = reconstruct_at_output(cur, (64, 64), f.jitter)
    surface = reconstruct_at_output(hit, (64, 64), f.jitter)[0] == 1  # output pixels whose 3x3 samples all hit
    assert torch.allclose(st[:, :6][surface.expand(-1, 6, -1, -1)], now[surface.expand(-1, 6, -1, -1)], atol=1e-6)
    assert torch.allclose(st[:, 6:][surface], weight[surface])
    # a static view of a kept history: the count grows by this frame's weight
    _, st2 = remodulate_at_output(*args, st, torch.zeros_like(f.motion), torch.ones_like(hit), f.jitter, (64, 64),
                                 0.1, 1.0)
    assert torch.allclose(st2[:, 6:][surface], 2 * weight[surface], atol=1e-5)


@pytest.mark.parametrize("method", TEMPORAL)
def test_upscaled_factors_pass_gradients_and_hold_in_half_precision(method, seq_x2):
    """The factors' knobs get finite, nonzero gradients through 3 upscaled frames (BPTT through the output-size
    state), and float16 / bfloat16 frames give finite outputs within 30 dB of float32."""
    frames = []
    for i in range(3):
        f = seq_x2.frame(i, channels=Denoiser(method).channels(seq_x2))
        f.extras = seq_x2.frame_extras()
        frames.append(f)
    refs = [seq_x2.reference(i).color for i in range(3)]
    params = dataclasses.replace(Denoiser(method).impl.Params(), factor_alpha=torch.tensor(0.6),
                                 factor_box_sigma=torch.tensor(1.5))
    d = Denoiser(method, params)
    outs, _ = d(frames)
    sum(((o / (1 + o) - r / (1 + r)) ** 2).mean() for o, r in zip(outs, refs)).backward()
    for k in ("factor_alpha", "factor_box_sigma"):
        g = d.knobs[k].grad
        assert g is not None and torch.isfinite(g) and float(g.abs()) > 0, f"{method}: {k} gradient {g}"
    with torch.no_grad():
        full = [o for o in Denoiser(method)(frames)[0]]
        for dtype in (torch.float16, torch.bfloat16):
            low, _ = Denoiser(method)([dataclasses.replace(f.to(dtype=dtype), extras=f.extras) for f in frames])
            for a, b in zip(low, full):
                assert a.shape == b.shape and torch.isfinite(a).all()
                assert float(psnr(a.float(), b)) > 30, f"{method} {dtype}: {float(psnr(a.float(), b)):.1f} dB from fp32"


@pytest.fixture(scope="module")
def rolling_ball_x2(render_sequence):
    """A textured ball rolling over a tiled floor, 32x32 -> 64x64: albedo and light vary inside an input pixel."""
    return Sequence(render_sequence("rolling_ball", frames=8, output_size=(64, 64), reference_spp=64, scale=2))


@pytest.mark.parametrize("method", ("svgf", "relax"))
def test_the_factors_at_output_size_keep_the_light_of_this_frames_factors(method, rolling_ball_x2):
    """``factor_energy_radius`` (docs/DENOISERS.md "Energy of the factors at output size"): the illumination times
    the factors accumulated at output size is rescaled to the light of the illumination times this frame's factors.
    SVGF measured 1.024 of the reference's light without, 1.005 with (26.64 -> 26.71 dB)."""
    from rtdenoise.evaluate import evaluate_frames

    def scores(radius):
        d = Denoiser(method, Denoiser(method).impl.Params(factor_energy_radius=radius))
        return evaluate_frames([o for _, o, _ in d.run_sequence(rolling_ball_x2)], rolling_ball_x2, with_flip=False,
                               regions=False)["mean"]

    on, off = scores(32), scores(0)
    e_on, e_off = on["energy"], off["energy"]
    assert abs(e_on - 1) < abs(e_off - 1) and abs(e_on - 1) < 0.02, (e_on, e_off)
    assert on["psnr"] > off["psnr"] - 0.05, (on["psnr"], off["psnr"])
