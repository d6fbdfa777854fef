"""Temporal anti-aliasing after a denoiser: it follows motion, keeps constants, stays finite, and helps real renders."""

from __future__ import annotations

import pytest
import torch

from rtdenoise.denoise import taa
from rtdenoise.metrics import psnr

pytestmark = pytest.mark.usefixtures("one_thread")


def run(frames, motions, params=None):
    p, state, outs = params or taa.Params(), None, []
    for c, m in zip(frames, motions):
        y, state = taa.step(c, m, state, p)
        outs.append(y)
    return outs


def test_constant_input_stays_constant_for_a_thousand_frames():
    c = torch.full((1, 3, 7, 9), 0.37)
    m = torch.randn(1, 2, 7, 9)  # any motion: every history read of a constant image is that constant
    outs = run([c] * 1000, [m] * 1000)
    assert max(float((o - c).abs().max()) for o in outs) < 1e-5


def test_history_follows_the_motion_vectors():
    """A textured image panning 1 px/frame to the right. With the true motion (previous minus current: -1 px in x)
    the history lines up and the output is the frame; with zero motion the clamped history lags behind."""
    torch.manual_seed(0)
    base = torch.rand(1, 3, 24, 40 + 12) * 4
    frames = [base[..., 12 - t: 12 - t + 40].contiguous() for t in range(12)]  # content moves right by t px
    true = torch.zeros(1, 2, 24, 40)
    true[:, 0] = -1.0
    ok = run(frames, [true] * 12)
    lag = run(frames, [torch.zeros_like(true)] * 12)
    inner = (..., slice(2, -2), slice(3, -3))  # away from the border that enters each frame
    err_ok = float((ok[-1] - frames[-1])[inner].abs().mean())
    err_lag = float((lag[-1] - frames[-1])[inner].abs().mean())
    assert err_ok < 1e-3 < 0.1 < err_lag, (err_ok, err_lag)


def test_off_screen_history_is_not_used():
    a, b = torch.full((1, 3, 5, 5), 1.0), torch.full((1, 3, 5, 5), 3.0)
    far = torch.full((1, 2, 5, 5), 100.0)
    out = run([a, b], [far, far])[-1]
    assert torch.allclose(out, b, atol=1e-5)


def test_an_emitter_rim_is_never_brighter_than_the_emitter():
    """A 1e4 emitter whose edge moved 1 px while the motion says 0.5 px: the bicubic history overshoots the rim
    (tonemapped luma 1.09) inside a mean + sigma box that also reaches above 1; the inverse tonemap of such a luma
    divided by its 1e-6 floor and lit 24 pixels at 1e6. The output stays within the brightest input."""
    prev = torch.zeros(1, 3, 8, 12)
    prev[..., :7] = 1e4
    cur = torch.zeros(1, 3, 8, 12)
    cur[..., :6] = 1e4
    motion = torch.zeros(1, 2, 8, 12)
    motion[:, 0] = 0.5
    out = run([prev, cur], [None, motion])[-1]
    assert float(out.max()) <= 1e4 * 1.001, float(out.max())


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), 1e6, 65504.0])
def test_extreme_values_stay_finite_and_local(bad):
    torch.manual_seed(1)
    frames = [torch.rand(1, 3, 9, 9) for _ in range(6)]
    frames[2] = frames[2].clone()
    frames[2][:, :, 4, 4] = bad
    motions = [torch.full((1, 2, 9, 9), float("nan"))] + [torch.zeros(1, 2, 9, 9)] * 5  # NaN motion: no history
    outs = run(frames, motions)
    assert all(torch.isfinite(o).all() for o in outs)
    # the clamp to the current neighbourhood removes a one-frame firefly from the next frame's output
    assert float(outs[3].max()) < 2.0


@pytest.mark.parametrize("size", [(1, 1), (2, 3), (5, 7)])
def test_tiny_and_odd_sizes(size):
    h, w = size
    frames = [torch.rand(2, 3, h, w) for _ in range(3)]
    outs = run(frames, [torch.zeros(2, 2, h, w)] * 3)
    assert all(o.shape == (2, 3, h, w) and torch.isfinite(o).all() for o in outs)


@pytest.mark.parametrize("dtype", [torch.float16, torch.bfloat16])
def test_half_precision_is_finite_and_close_to_float32(dtype):
    torch.manual_seed(2)
    frames = [torch.rand(1, 3, 16, 16) * 3 for _ in range(5)]
    motions = [torch.randn(1, 2, 16, 16) * 0.3 for _ in range(5)]
    ref = run(frames, motions)
    half = run([f.to(dtype) for f in frames], [m.to(dtype) for m in motions])
    for r, o in zip(ref, half):
        assert o.dtype == dtype and torch.isfinite(o).all()
        assert float((o.float() - r).abs().max()) < 0.05 * 3


def test_gradcheck_and_gradients_reach_both_knobs():
    torch.manual_seed(3)
    frames = [torch.rand(1, 3, 5, 6, dtype=torch.float64) + 0.1 for _ in range(3)]
    motions = [torch.randn(1, 2, 5, 6, dtype=torch.float64) * 0.3 for _ in range(3)]

    def f(alpha, sigma):
        p = taa.Params(alpha=alpha, color_box_sigma=sigma)
        return run(frames, motions, p)[-1].sum()

    args = (torch.tensor(0.3, dtype=torch.float64, requires_grad=True),
            torch.tensor(1.2, dtype=torch.float64, requires_grad=True))
    assert torch.autograd.gradcheck(f, args, eps=1e-6, atol=1e-5)
    f(*args).backward()
    assert all(a.grad is not None and torch.isfinite(a.grad) and a.grad != 0 for a in args)


def test_taa_after_svgf_lowers_the_error_on_a_real_render(render_sequence):
    """A real Mitsuba render (moving camera, jittered 1-spp input, antialiased reference): TAA after the paper's
    SVGF (remodulated with this frame's albedo and emission, whose aliasing TAA removes; the default SVGF
    supersamples them itself, docs/DENOISERS.md)."""
    from rtdenoise.app.methods import run_method
    from rtdenoise.sequence import Sequence

    seq = Sequence(render_sequence("diffuse_box", frames=8, output_size=(48, 48)))
    paper = {"supersample_factors": False}
    plain = [o for _, o, _ in run_method("svgf", seq, overrides=paper)[0]]
    with_taa = [o for _, o, _ in run_method("svgf", seq, overrides=paper, taa=True)[0]]
    refs = [seq.reference(i).color for i in range(len(seq))]
    assert torch.equal(plain[0], with_taa[0])  # frame 0 has no history
    gain = [float(psnr(b, r) - psnr(a, r)) for a, b, r in zip(plain[4:], with_taa[4:], refs[4:])]
    assert min(gain) > 0.2, gain


def test_an_exact_static_image_is_a_fixed_point(conformance_dir):
    """The conformance room's 256-spp reference, held still for 30 frames: TAA leaves it as it is (> 45 dB)."""
    from rtdenoise.sequence import Sequence

    ref = Sequence(conformance_dir / "room_x1").reference(0).color
    out = run([ref] * 30, [torch.zeros(1, 2, *ref.shape[-2:])] * 30)[-1]
    assert float(psnr(out, ref)) > 45
