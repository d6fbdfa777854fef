"""The affinity filter network (models/affinity.py): gradients, numerics, the reset state, every scale, export
parity, cost, the SVGF-like prior and training end to end. Real renders only (the conformance rooms, a smoke
render)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import torch

from rtdenoise.evaluate import evaluate_frames
from rtdenoise.metrics import psnr
from rtdenoise.models.affinity import AffinityDenoiser, AffinityState, macs_per_output_pixel
from rtdenoise.models.config import AffinityConfig
from rtdenoise.models.infer import load_model, save_model, sequence_channels
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    return AffinityDenoiser(AffinityConfig()).eval()


def _run(m, seq: Sequence | None, frames=None):
    state, outs = None, []
    for f in frames if frames is not None else seq.frames(channels=sequence_channels(m.cfg, seq)):
        with torch.no_grad():
            y, state = m(f, state, None if seq is None else seq.meta.output_size)
        outs.append(y)
    return outs, state


def test_gradients_reach_every_parameter_through_3_frames(room):
    torch.manual_seed(0)
    m = AffinityDenoiser(AffinityConfig()).train()
    state, loss = None, 0.0
    for f in room[:3]:
        y, state = m(f, state)
        loss = loss + y.mean()
    loss.backward()
    grads = {n: p.grad.abs().max().item() if p.grad is not None else 0.0 for n, p in m.named_parameters()}
    dead = [n for n, g in grads.items() if not (g > 0 and math.isfinite(g))]
    assert not dead, dead


def test_half_precision_is_finite_and_close(model, room):
    f = room[1]
    f.color[0, :, 5, 5] = 1e6
    with torch.no_grad():
        y32, s32 = model(f, None)
        y32, _ = model(room[2], s32)
        m16 = AffinityDenoiser(model.cfg).eval()
        m16.load_state_dict(model.state_dict())
        m16 = m16.half()
        y16, s16 = m16(f.to(dtype=torch.float16), None)
        y16, _ = m16(room[2].to(dtype=torch.float16), s16)
    assert torch.isfinite(y16).all()
    rel = ((y16.float() - y32).abs() / (y32.abs() + 1e-2)).median().item()
    assert rel < 0.02, rel


def test_fireflies_nan_inf_and_black_frames(model, room):
    f0 = room[0]
    fire = dataclasses.replace(f0, color=f0.color.clone())
    fire.color[0, :, 10, 10] = 1e6
    bad = dataclasses.replace(f0, color=f0.color.clone(), normal=f0.normal.clone(), depth=f0.depth.clone(),
                              motion=f0.motion.clone())
    bad.color[0, 0, 3:6, 3:6] = float("nan")
    bad.color[0, 1, 20, 20] = float("inf")
    bad.normal[0, :, 30, 30] = float("nan")
    bad.depth[0, :, 31, 31] = float("inf")
    bad.motion[0, :, 40, 40] = float("nan")
    black = dataclasses.replace(f0, color=torch.zeros_like(f0.color), emission=torch.zeros_like(f0.emission))
    with torch.no_grad():
        state = None
        for f in (fire, bad, fire, room[1]):
            y, state = model(f, state)
            assert torch.isfinite(y).all()
            assert all(torch.isfinite(t).all() for t in (state.illumination, state.factors, state.history))
        yb, _ = model(black, None)
        yb2, _ = model(black, model(black, None)[1])
    # fireflies and +Inf are clamped at the fp16 ceiling (max_radiance), never amplified past it; the 5-level
    # footprint spreads two 65504 samples over the 64x64 room: the median rises ~16 %, not more
    clean, _ = _run(model, None, [room[0], room[0], room[0], room[1]])
    assert y.max().item() <= 65504
    assert abs(y.median().item() - clean[-1].median().item()) < 0.3 * clean[-1].median().item()
    assert yb.abs().max().item() <= 1e-3 and yb2.abs().max().item() <= 1e-3


def test_a_reset_state_with_garbage_gives_exactly_the_first_frame_output(model, room):
    f = room[2]
    with torch.no_grad():
        y0, s0 = model(f, None)
        _, real = model(room[1], model(room[0], None)[1])
        garbage = AffinityState(**{k.name: None if getattr(real, k.name) is None else
                                   torch.full_like(getattr(real, k.name), float("nan"))
                                   for k in dataclasses.fields(real)})
        garbage.valid = torch.zeros_like(real.valid)
        garbage.illumination = torch.full_like(real.illumination, 7.0)
        y1, s1 = model(f, garbage)
    assert torch.equal(y0, y1)
    assert torch.equal(s0.illumination, s1.illumination) and torch.equal(s0.factors, s1.factors)


@pytest.mark.parametrize("name", ["room_x1", "room_x2"])
def test_one_model_outputs_at_output_size_at_scales_1_and_2(model, conformance_dir, name):
    seq = Sequence(conformance_dir / name)
    outs, state = _run(model, seq)
    w, h = seq.meta.output_size
    assert all(y.shape == (1, 3, h, w) for y in outs)
    # the supersampled factors live at output size when upscaling (the filters' TAAU path)
    assert state.factors.shape[-2:] == (h, w) and state.illumination.shape[-2:] == tuple(seq.meta.input_size[::-1])
    res = evaluate_frames(outs, seq)["mean"]
    assert res["psnr"] > 20.0, res


def test_macs_per_output_pixel_including_the_filter_taps_within_40k(model):
    macs = macs_per_output_pixel(model, (64, 64), 1.0)
    assert macs["filters"] > 2000  # the taps are counted: 5 levels x 24 taps x 22 MAC alone are 2640
    assert macs["total"] <= 40_000, macs
    assert macs_per_output_pixel(model, (32, 32), 2.0)["total"] < macs["total"] / 3


def test_untrained_model_starts_within_half_a_db_of_svgf(model, conformance_dir):
    """The prior: an SVGF-like edge-stopping a-trous with SVGF's temporal schedule (module docstring)."""
    from rtdenoise.app.methods import run_method

    seq = Sequence(conformance_dir / "room_x1")
    ours = evaluate_frames(_run(model, seq)[0], seq)["mean"]["psnr"]
    frames, _ = run_method("svgf", seq)
    svgf = evaluate_frames([y for _, y, _ in frames], seq)["mean"]["psnr"]
    assert ours >= svgf - 0.5, (ours, svgf)


@pytest.mark.slow
def test_onnx_matches_torch_over_8_frames_at_two_resolutions(model, render_sequence, tmp_path):
    from rtdenoise.export.onnx_affinity import export_affinity
    from rtdenoise.export.runtime import OnnxStep
    from rtdenoise.metrics import tonemap

    path = export_affinity(model, tmp_path / "affinity_x1.onnx", scale=1)
    for size in [(32, 32), (40, 24)]:
        seq = Sequence(render_sequence("smoke", frames=8, output_size=size, scale=1))
        rt = OnnxStep(path)
        torch_out, _ = _run(model, seq, seq.frames(channels=rt.frame_inputs))
        errs = []
        for f, y in zip(seq.frames(channels=rt.frame_inputs), torch_out):
            g = rt.step({n: getattr(f, n).numpy() for n in rt.frame_inputs}, f.jitter.numpy(), seq.meta.output_size)
            errs.append((tonemap(torch.from_numpy(np.asarray(g, np.float32))) - tonemap(y)).abs().max().item())
        assert len(errs) == 8 and max(errs) <= 1e-4, (size, errs)


def test_trains_end_to_end_with_bptt_on_two_scales_and_denoises_from_the_cli(conformance_dir, tmp_path):
    from rtdenoise.app.methods import denoise_sequence
    from rtdenoise.training.config import TrainConfig
    from rtdenoise.training.train import train

    cfg = TrainConfig.model_validate({
        "model": {"arch": "affinity", "width": 8, "levels": 2},
        "data": {"train": [str(conformance_dir / "room_x1"), str(conformance_dir / "room_x2")], "clip_frames": 3,
                 "crop": 32, "batch": 2},
        "loss": {"perceptual_weight": 0.0},
        "optim": {"steps": 4, "lr": 1e-3},
        "run": {"out": str(tmp_path / "run"), "tensorboard": False, "threads": 1, "checkpoint_every": 4}})
    summary = train(cfg)
    assert summary["finished"] and math.isfinite(summary["last_loss"])
    m = load_model(tmp_path / "run" / "model.pt")
    assert isinstance(m, AffinityDenoiser) and m.cfg.levels == 2
    for name in ("room_x1", "room_x2"):
        denoise_sequence("neural", conformance_dir / name, tmp_path / name, model=tmp_path / "run" / "model.pt")
        assert len(list((tmp_path / name).glob("*.exr"))) == 4


def test_a_model_file_round_trips_exactly(model, room, tmp_path):
    save_model(tmp_path / "a.pt", model)
    back = load_model(tmp_path / "a.pt")
    with torch.no_grad():
        assert torch.equal(model(room[0], None)[0], back(room[0], None)[0])


@pytest.mark.slow
def test_onnx_2x_graph_matches_torch_at_output_size(model, conformance_dir, tmp_path):
    """The 2x graph remodulates at output size with the factors accumulated there (the filters' TAAU path)."""
    from rtdenoise.export.onnx_affinity import export_affinity
    from rtdenoise.export.runtime import OnnxStep
    from rtdenoise.metrics import tonemap

    seq = Sequence(conformance_dir / "room_x2")
    rt = OnnxStep(export_affinity(model, tmp_path / "affinity_x2.onnx", scale=2))
    frames = list(seq.frames(channels=rt.frame_inputs)) * 2  # 8 steps (the jump back at step 4 is a cut)
    errs = []
    for f, y in zip(frames, _run(model, seq, frames)[0]):
        g = rt.step({n: getattr(f, n).numpy() for n in rt.frame_inputs}, f.jitter.numpy(), seq.meta.output_size)
        assert g.shape == (1, 3, 64, 64)
        errs.append((tonemap(torch.from_numpy(np.asarray(g, np.float32))) - tonemap(y)).abs().max().item())
    assert len(errs) == 8 and max(errs) <= 1e-4, errs


def _with_gradients(base: AffinityDenoiser) -> AffinityDenoiser:
    """``base`` switched to gradient_input the way training's run.init does it (the new input starts at zero)."""
    from rtdenoise.training.train import init_state

    cfg = base.cfg.model_copy(update={"gradient_input": True})
    m = AffinityDenoiser(cfg).eval()
    m.load_state_dict(init_state(base, cfg, "test"))
    return m


def test_gradient_input_without_reshade_computes_exactly_what_the_init_model_computes(model, room):
    grad = _with_gradients(model)
    frames = [dataclasses.replace(f, reshade=None) for f in room]
    ours, state = _run(grad, None, frames)
    theirs, _ = _run(model, None, frames)
    assert state.luminance is not None
    assert all(torch.equal(a, b) for a, b in zip(ours, theirs))


def test_gradient_input_follows_a_light_switch_that_plain_reprojection_lags(model, render_sequence):
    """The switch at frame 2 of a light_switch render: A-SVGF's lambda drops the stale history there."""
    seq = Sequence(render_sequence("light_switch", frames=6, output_size=(32, 32), reshade=True))
    frames = list(seq.frames(channels=list(dict.fromkeys(sequence_channels(model.cfg, seq) + ["reshade"]))))
    grad = _with_gradients(model)
    after = slice(2, 6)
    refs = [seq.reference(i).color for i in range(len(frames))]
    scores = {name: [psnr(o, r).item() for o, r in zip(_run(m, seq, frames)[0], refs)]
              for name, m in (("plain", model), ("gradients", grad))}
    assert scores["gradients"][:2] == pytest.approx(scores["plain"][:2], abs=0.2)  # no change, no lambda
    gain = np.mean(scores["gradients"][after]) - np.mean(scores["plain"][after])
    assert gain >= 1.0, scores


@pytest.mark.slow
def test_onnx_with_gradient_input_matches_torch_over_8_frames(model, render_sequence, tmp_path):
    from rtdenoise.export.onnx_affinity import export_affinity
    from rtdenoise.export.runtime import OnnxStep
    from rtdenoise.metrics import tonemap

    grad = _with_gradients(model)
    path = export_affinity(grad, tmp_path / "affinity_grad_x1.onnx", scale=1)
    seq = Sequence(render_sequence("light_switch", frames=8, output_size=(40, 24), reshade=True))
    rt = OnnxStep(path)
    assert "reshade" in rt.frame_inputs
    torch_out, _ = _run(grad, seq, seq.frames(channels=rt.frame_inputs))
    errs = []
    for f, y in zip(seq.frames(channels=rt.frame_inputs), torch_out):
        g = rt.step({n: getattr(f, n).numpy() for n in rt.frame_inputs}, f.jitter.numpy(), seq.meta.output_size)
        errs.append((tonemap(torch.from_numpy(np.asarray(g, np.float32))) - tonemap(y)).abs().max().item())
    assert len(errs) == 8 and max(errs) <= 1e-4, errs
