"""The recurrent denoise+upscale network: shapes, warping geometry, sample placement, numerical extremes."""

from __future__ import annotations

import pytest
import torch

from rtdenoise.models.config import ModelConfig
from rtdenoise.models.network import (
    RecurrentDenoiser,
    count_parameters,
    dummy_frame,
    macs_per_output_pixel,
    output_size_for,
)
from rtdenoise.models.warp import jitter_splat, motion_at_output, warp_previous_output
from rtdenoise.sequence import Sequence

SCALES = [1.0, 1.3, 1.5, 1.7, 2.0, 3.0]


@pytest.mark.parametrize("scale", SCALES)
@pytest.mark.parametrize("size", [(16, 16), (23, 17), (5, 3)])
def test_output_shape_at_every_scale_and_odd_size(scale, size):
    torch.manual_seed(0)
    m = RecurrentDenoiser(ModelConfig(scale=scale))
    f = dummy_frame(m.cfg, *size)
    wo, ho = output_size_for(size, scale)
    y, st = m(f, None)
    assert y.shape == (1, 3, ho, wo)
    y2, st2 = m(f, st)
    assert y2.shape == (1, 3, ho, wo) and st2.illum.shape == (1, 3, ho, wo)
    assert torch.isfinite(y2).all()


def test_explicit_output_size_wins(conformance_dir):
    seq = Sequence(conformance_dir / "room_x2")
    m = RecurrentDenoiser(ModelConfig(scale=2.0, inputs=["albedo", "normal", "depth", "motion", "jitter"]))
    y, _ = m(seq.frame(0), None, out_size=seq.meta.output_size)
    assert y.shape == (1, 3, 64, 64)


def test_warp_moves_content_by_known_translation():
    # a bright dot at output pixel (10, 7); the surface moved +3 px right between frames at scale 2, i.e. the
    # previous projection is 1.5 input px = 3 output px to the left: motion = -1.5 input px in x.
    prev = torch.zeros(1, 1, 20, 24)
    prev[0, 0, 7, 10] = 1.0
    motion = torch.zeros(1, 2, 10, 12)
    motion[:, 0] = -1.5
    m_out = motion_at_output(motion, torch.zeros(1, 2), 2.0, (24, 20))
    warped, onscreen = warp_previous_output(prev, m_out, 2.0)
    assert warped[0, 0, 7, 13].item() == pytest.approx(1.0, abs=1e-5)
    assert warped.sum().item() == pytest.approx(1.0, abs=1e-5)
    assert onscreen[0, 0, :, :3].sum() == 0 and onscreen[0, 0, :, 3:].min() == 1  # columns 0-2 came from off-screen


def test_warp_with_real_motion_vectors_aligns_previous_positions(conformance_dir):
    """Warp frame t-1's (unjittered-grid) positions with frame t's motion: static surfaces line up."""
    seq = Sequence(conformance_dir / "room_x1")
    f0, f1 = seq.frame(0), seq.frame(1)
    m_out = motion_at_output(f1.motion, f1.jitter, 1.0, seq.meta.output_size)
    # resample frame 0's position onto its own unjittered grid first (it was rendered at centre + jitter_0)
    from rtdenoise.models.warp import output_grid, sample

    p0 = sample(f0.position, output_grid(seq.meta.output_size, f0.position) - f0.jitter.view(1, 2, 1, 1))
    p1 = sample(f1.position, output_grid(seq.meta.output_size, f1.position) - f1.jitter.view(1, 2, 1, 1))
    warped, onscreen = warp_previous_output(p0, m_out, 1.0)
    static = (f1.object_id != 4) & (f1.object_id > 0)  # id 4: the moving sphere in this scene
    static = static & (onscreen > 0)
    err = (warped - p1).norm(dim=1, keepdim=True)[static]
    assert err.median().item() < 0.02  # scene ~4 units wide: sub-pixel agreement (bilinear on edges aside)


@pytest.mark.parametrize("scale", [1.0, 1.5, 2.0, 3.0])
def test_jitter_splat_places_samples_where_they_were_taken(scale):
    h, w = 6, 8
    x = torch.arange(h * w, dtype=torch.float32).view(1, 1, h, w)
    jitter = torch.tensor([[0.3, -0.2]])
    wo, ho = output_size_for((w, h), scale)
    splat, mask = jitter_splat(x, jitter, scale, (wo, ho))
    # every input sample lands exactly once, on the output pixel containing (i + 0.5 + j) * scale
    assert mask.sum().item() == h * w
    for iy in range(h):
        for ix in range(w):
            ox = int((ix + 0.5 + 0.3) * scale)
            oy = int((iy + 0.5 - 0.2) * scale)
            assert mask[0, 0, oy, ox] == 1 and splat[0, 0, oy, ox] == x[0, 0, iy, ix]


def test_sizes_report_params_and_macs():
    macs = {s: macs_per_output_pixel(RecurrentDenoiser(ModelConfig(size=s, scale=1.0))) for s in ("tiny", "small", "base")}
    assert macs["tiny"] <= 30_000 < macs["small"] < macs["base"]
    assert count_parameters(RecurrentDenoiser(ModelConfig(size="tiny"))) < 100_000


def _extreme_frames(cfg, w=12, h=10):
    f = dummy_frame(cfg, w, h)
    yield "black", dummy_frame(cfg, w, h).map(lambda t: t * 0)
    g = dummy_frame(cfg, w, h)
    g.color[0, :, 3, 4] = 1e6
    g.color[0, :, 5, 5] = 65504
    yield "firefly", g
    n = dummy_frame(cfg, w, h)
    n.color[0, 0, 1, 1] = float("nan")
    n.color[0, 1, 2, 2] = float("inf")
    n.color[0, 2, 3, 3] = float("-inf")
    n.normal[0, :, 4, 4] = float("nan")
    n.depth[0, 0, 5, 5] = float("inf")
    n.motion[0, :, 6, 6] = float("nan")
    yield "nonfinite", n
    z = dummy_frame(cfg, w, h)
    z.albedo.zero_()
    yield "zero_albedo", z
    o = dummy_frame(cfg, w, h)
    o.motion.fill_(1e4)
    yield "offscreen_motion", o
    yield "ones", f


@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_network_outputs_finite_at_the_extremes(scale):
    torch.manual_seed(0)
    m = RecurrentDenoiser(ModelConfig(scale=scale))
    for name, f in _extreme_frames(m.cfg):
        st = None
        for _ in range(3):
            y, st = m(f, st)
            assert torch.isfinite(y).all(), name
            assert torch.isfinite(st.illum).all() and torch.isfinite(st.hidden).all(), name


@pytest.mark.parametrize("dtype", [torch.float16, torch.bfloat16])
def test_half_precision_inference_is_finite_and_close(dtype):
    torch.manual_seed(0)
    m = RecurrentDenoiser(ModelConfig(scale=2.0)).eval()
    f = dummy_frame(m.cfg, 16, 12)
    f.color[0, :, 3, 3] = 1e6
    with torch.no_grad():
        y32, _ = m(f, None)
        y16, _ = m.to(dtype)(f.to(dtype=dtype), None)
    assert torch.isfinite(y16).all()
    rel = ((y16.float() - y32).abs() / (y32.abs() + 1e-2)).median().item()
    assert rel < 0.05


def test_reset_state_is_the_first_frame_and_ignores_stale_history():
    from rtdenoise.models.network import RecurrentState

    torch.manual_seed(0)
    m = RecurrentDenoiser(ModelConfig(scale=2.0)).eval()
    f = dummy_frame(m.cfg, 12, 10)
    y0, _ = m(f, None)
    stale = RecurrentState.reset(1, m.n_hidden, (24, 20), f.color)
    stale.illum.fill_(5.0)  # garbage that a camera cut must not show
    stale.hidden.fill_(0.7)
    y1, _ = m(f, stale)
    assert torch.equal(y0, y1)


def test_an_appended_input_starts_from_the_init_models_exact_output(room):
    """Fine-tuning with a new input (phase 6 adds the emission): the expanded first convolution gets zero weights for
    the new channels, so on real frames the new network equals the init one until training moves them."""
    from rtdenoise.training.train import init_state

    torch.manual_seed(0)
    base = ModelConfig(size="tiny")
    init = RecurrentDenoiser(base).eval()
    cfg = base.model_copy(update={"inputs": base.inputs + ["emission"]})
    new = RecurrentDenoiser(cfg)
    new.load_state_dict(init_state(init, cfg, "test"))
    new.eval()
    sa = sb = None
    with torch.no_grad():
        for f in room:
            a, sa = init(f, sa)
            b, sb = new(f, sb)
            assert torch.equal(a, b)
    with pytest.raises(ValueError, match="only inputs appended at the end"):
        init_state(init, base.model_copy(update={"size": "small"}), "test")
