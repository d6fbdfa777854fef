"""ReLAX's history antilag, slow-rate moments, per-step diffuse lobe and virtual-motion hit distance (NRD), on the
bundled conformance room (a real render: a rough gold sphere of radius 0.35 at (0.6, 0.35, 0.2), a cube, a floor).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise.common.color import luminance
from rtdenoise.denoise.relax import Params
from rtdenoise.denoise.relax.atrous import relax_atrous
from rtdenoise.denoise.relax.demodulate import demodulate_signals
from rtdenoise.denoise.relax.history_clamp import history_clamp
from rtdenoise.denoise.relax.pack import fast, history, moments, pack, slow
from rtdenoise.denoise.relax.temporal import curvature_along_motion, min_hit_distance_3x3, thin_lens
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).parent / "data" / "conformance" / "room_x1"
SPHERE_RADIUS = 0.35

pytestmark = pytest.mark.usefixtures("one_thread")

OLD_BEHAVIOUR = {"antilag_acceleration": 0.0, "antilag_reset": 0.0, "moments_at_slow_rate": False,
                 "lobe_fraction_per_step": False, "virtual_hitdist_min_3x3": False, "virtual_curvature": False}


def params(**kw) -> Params:
    return Params.from_dict({**Params().to_dict(), **kw})


@pytest.fixture(scope="module")
def frame0():
    return Sequence(ROOM).frame(0)


def dimmed(f, k: float):
    """The same frame with every light scaled by k (radiance is linear in the emitters)."""
    return dataclasses.replace(f, color=f.color * k, diffuse=f.diffuse * k, specular=f.specular * k,
                               emission=f.emission * k, motion=torch.zeros_like(f.motion))


def test_relax_antilag_follows_a_light_switch_faster_than_the_clamp_alone(frame0):
    # a static view, lit for 10 frames, then the light drops to 5 %: the accumulated (slow) history lags
    before = [dimmed(frame0, 1.0)] * 10
    after = [dimmed(frame0, 0.05)] * 3
    hit = frame0.depth > 0
    ratio = {}
    for name, p in (("clamp", params(**OLD_BEHAVIOUR)), ("antilag", params())):
        with torch.no_grad():
            _, lit = Denoiser("relax", p)(before)
            _, dim = Denoiser("relax", p)(before + after)
        ratio[name] = float(luminance(slow(dim.diffuse.float()))[hit].mean()
                            / luminance(slow(lit.diffuse.float()))[hit].mean())
    # the true ratio is 0.05; three frames after the switch the antilag is closer to it (measured 0.67 vs 0.75:
    # the 5x5 box of a history of one repeated 1-spp frame is wide, so the clamp and the reset act little)
    assert ratio["antilag"] < ratio["clamp"] - 0.05, ratio
    assert ratio["antilag"] > 0.05, ratio


def test_relax_history_clamp_without_antilag_only_clamps_the_slow_history(frame0):
    hit = (frame0.depth > 0).float()
    noisy = frame0.diffuse
    fast_colour = noisy * 2.0  # a lagging fast history
    slow_colour = noisy * 3.0 + 0.5  # far outside the fast box
    lum = luminance(slow_colour)
    packed = pack(slow_colour, fast_colour, torch.cat([lum, lum * lum + 0.1], 1), torch.full_like(lum, 10.0))
    out = history_clamp(packed, noisy, hit, params(antilag_acceleration=0.0, antilag_reset=0.0))
    surf = hit.bool().expand_as(fast_colour)
    assert torch.equal(fast(out)[surf], fast_colour[surf])  # no acceleration, no reset: fast untouched
    assert float((slow(out) - slow_colour).abs().max()) > 0.1  # the clamp acted
    # with acceleration and reset the fast history moves toward this frame's input, never away from it
    moved = history_clamp(packed, noisy, hit, params())
    before = luminance((fast_colour - noisy).abs())[hit.bool()]
    after = luminance((fast(moved) - noisy).abs())[hit.bool()]
    assert float(after.mean()) < 0.95 * float(before.mean())


def test_relax_second_moment_correction_keeps_the_variance(frame0):
    hit = (frame0.depth > 0).float()
    noisy = frame0.diffuse
    slow_colour = noisy * 2.0 + 0.2
    lum = luminance(slow_colour)
    m = torch.cat([lum, lum * lum + 0.05], 1)  # variance 0.05 around the slow colour's luminance
    packed = pack(slow_colour, noisy, m, torch.full_like(lum, 10.0))
    out = history_clamp(packed, noisy, hit, params())
    surf = hit.bool()
    var_in = (m[:, 1:2] - m[:, :1] ** 2)[surf]
    mo = moments(out)
    var_out = (mo[:, 1:2] - mo[:, :1] ** 2)[surf]
    assert float((slow(out) - slow_colour).abs().max()) > 0.1
    assert torch.allclose(var_out, var_in, atol=1e-4)
    # the first moment follows the slow colour it belongs to
    assert torch.allclose(mo[:, :1][surf], luminance(slow(out))[surf], atol=1e-4)


def test_relax_moments_at_the_slow_rate_stay_the_slow_history_luminance():
    # through reprojection, history fix, clamp and antilag the first moment stays the slow colour's luminance,
    # so m2 - m1^2 is the variance of the samples the slow history holds (NRD keeps m2 beside the slow colour)
    seq = Sequence(ROOM)
    frames = [seq.frame(i) for i in range(len(seq))]
    with torch.no_grad():
        _, state = Denoiser("relax", params())(frames)
    hit = frames[-1].depth > 0
    for packed in (state.diffuse.float(), state.specular.float()):
        gap = (moments(packed)[:, :1] - luminance(slow(packed))).abs()[hit]
        assert float(gap.max()) < 1e-3 * max(1.0, float(luminance(slow(packed))[hit].max()))
    assert abs(float(history(state.diffuse).max()) - 4.0) < 1e-3  # four frames accumulated


def test_relax_diffuse_lobe_tightens_at_wider_steps(frame0):
    g = demodulate_signals(frame0, 65504.0).guide
    signal = (frame0.normal[:, 1:2].clamp_min(0)).repeat(1, 3, 1, 1) * g.hit  # varies with the normal only
    var = torch.full_like(g.depth, 1e6)  # the luminance weight lets everything through
    outs = {}
    for per_step in (False, True):
        p = params(lobe_fraction_per_step=per_step, atrous_iterations=4)
        outs[per_step] = relax_atrous(signal, var, g, None, p.phi_luminance_diffuse, p, False)
    one = {}
    for per_step in (False, True):
        p = params(lobe_fraction_per_step=per_step, atrous_iterations=1)
        one[per_step] = relax_atrous(signal, var, g, None, p.phi_luminance_diffuse, p, False)
    assert torch.equal(one[False], one[True])  # step 1: sqrt(1) = 1
    hit = g.hit.bool().expand_as(signal)
    blur = {s: float((outs[s] - signal).abs()[hit].mean()) for s in outs}
    assert blur[True] < 0.9 * blur[False]


def test_relax_curvature_of_the_sphere_is_one_over_its_radius(frame0):
    g = demodulate_signals(frame0, 65504.0).guide
    cam = frame0.camera.to_world[:, :3, 3].view(-1, 3, 1, 1).to(g.position.dtype)
    c = curvature_along_motion(g, cam, torch.zeros_like(frame0.motion))
    sphere = (frame0.roughness - 0.316).abs() < 1e-3
    inner = sphere & torch.roll(sphere, -1, 3) & torch.roll(sphere, -1, 2)  # right and lower neighbours too
    assert int(inner.sum()) > 50
    assert abs(float(c[inner].median()) - 1 / SPHERE_RADIUS) < 0.15 / SPHERE_RADIUS
    floor = (frame0.normal[:, 1:2] > 0.999) & (frame0.roughness > 0.5)
    flat = floor & torch.roll(floor, -1, 3) & torch.roll(floor, -1, 2)
    assert float(c[flat].abs().max()) < 1e-2
    # a convex mirror images the environment (1000 units away) at its focal distance R / 2
    focus = thin_lens(torch.tensor(1e3), torch.tensor(1 / SPHERE_RADIUS))
    assert abs(float(focus) - SPHERE_RADIUS / 2) < 1e-3


def test_relax_virtual_motion_takes_the_nearest_hit_of_the_3x3(frame0):
    hit = (frame0.depth > 0).float()
    d = frame0.specular_hitdist.clone()
    d = torch.where(d > 0, d, torch.full_like(d, 1e3))
    m = min_hit_distance_3x3(d, hit)
    surf = hit.bool()
    assert bool((m[surf] <= d[surf]).all())
    y, x = 30, 30
    window = torch.where(hit.bool(), d, torch.full_like(d, float("inf")))[0, 0, y - 1:y + 2, x - 1:x + 2]
    assert float(m[0, 0, y, x]) == float(window.min())
