"""Supersampled remodulation factors (denoise/common/remodulation.py), on the conformance room (real renders).

- over the room's jittered frames the temporal methods get closer to the 256-spp reference with them than without;
- an emitter that switches off is dark in the very next frame (no ghost), an unchanged view is a fixed point;
- where the filter's reprojection rejects the history (or the view moves off screen) the factors start afresh;
- NaN and Inf in albedo and emission never reach the factors' state (they are sanitised before it).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise.common.remodulation import supersample_factors
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.metrics import psnr
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).parent / "data" / "conformance" / "room_x1"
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
    """This frame's own factors, packed as the method packs them."""
    from rtdenoise.denoise.common.inputs import factors_of, prepare
    from rtdenoise.denoise.relax.demodulate import factors_of as relax_factors_of, split

    if method == "relax":
        return [relax_factors_of(split(f, 65504.0))]
    return [factors_of(prepare(f, 65504.0, 1e-3, specular_in_albedo=True))]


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


@pytest.mark.parametrize("method", TEMPORAL)
def test_supersampled_state_stays_finite_with_nan_and_inf_in_the_factors(method, seq):
    d = Denoiser(method)
    state = None
    with torch.no_grad():
        for i in range(3):
            f = seq.frame(i, channels=d.channels(seq), finite_gbuffers=False)
            f.extras = {}
            f.albedo[..., :5, :5] = float("nan")
            f.emission[..., 10:15, :5] = float("inf")
            out, state = d.step(f, state)
            assert torch.isfinite(out).all() and torch.isfinite(state.factors).all()
