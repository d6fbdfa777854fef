"""ONNX export of the network: recurrence carried explicitly, any resolution from one file, parity with torch."""

from __future__ import annotations


import numpy as np
import onnx
import pytest
import torch

from rtdenoise.export.onnx_network import export_network
from rtdenoise.export.runtime import OnnxStep
from rtdenoise.metrics import tonemap
from rtdenoise.models.config import ModelConfig
from rtdenoise.models.network import RecurrentDenoiser
from rtdenoise.sequence import Sequence
from torchless import run_without_torch


@pytest.fixture(scope="module")
def model_x2():
    torch.manual_seed(0)
    return RecurrentDenoiser(ModelConfig(scale=2.0, inputs=["albedo", "normal", "depth", "motion", "jitter"])).eval()


@pytest.fixture(scope="module")
def onnx_x2(model_x2, tmp_path_factory):
    return export_network(model_x2, tmp_path_factory.mktemp("onnx") / "x2.onnx")


def _parity(model, path, seq_dir):
    seq = Sequence(seq_dir)
    rt = OnnxStep(path)
    state, errs = None, []
    for f in seq.frames(channels=rt.frame_inputs):
        with torch.no_grad():
            y, state = model(f, state, seq.meta.output_size)
        g = rt.step({n: getattr(f, n).numpy() for n in rt.frame_inputs}, f.jitter.numpy(), seq.meta.output_size)
        errs.append((tonemap(torch.from_numpy(np.asarray(g, np.float32))) - tonemap(y)).abs().max().item())
    return errs


@pytest.mark.slow
def test_onnx_matches_torch_over_8_frames_at_two_resolutions(model_x2, onnx_x2, render_sequence):
    for size in [(32, 32), (48, 24)]:
        seq = render_sequence("smoke", frames=8, output_size=size, scale=2)
        errs = _parity(model_x2, onnx_x2, seq)
        assert len(errs) == 8 and max(errs) <= 1e-4, (size, errs)


def test_exported_graph_passes_full_check_and_carries_metadata(onnx_x2):
    m = onnx.load(str(onnx_x2))
    onnx.checker.check_model(m, full_check=True)
    meta = {p.key: p.value for p in m.metadata_props}
    assert meta["format"] == "rtdenoise-onnx" and meta["scale"] == "2"
    assert [i.name for i in m.graph.input][-3:] == ["prev_illum", "prev_hidden", "prev_valid"]
    assert [o.name for o in m.graph.output] == ["output", "illum", "hidden", "valid"]
    for k in ("rtdenoise_version", "config_hash", "normalisation", "exposure", "inputs"):
        assert meta[k]


def test_onnx_runs_in_a_process_that_cannot_import_torch(onnx_x2, conformance_dir):
    run_without_torch(f"""
rt = runtime.OnnxStep({str(onnx_x2)!r})
frame = {{n: np.random.rand(1, {{'depth': 1, 'motion': 2}}.get(n, 3), 20, 30).astype(np.float32) for n in rt.frame_inputs}}
y = rt.step(frame, np.zeros((1, 2), np.float32), (60, 40))
y = rt.step(frame, np.zeros((1, 2), np.float32), (60, 40))
assert y.shape == (1, 3, 40, 60) and np.isfinite(y).all()
""")


def test_fp16_export_is_close_and_finite_at_extremes(model_x2, tmp_path, conformance_dir):
    p = export_network(model_x2, tmp_path / "x2_fp16.onnx", fp16=True)
    errs = _parity(model_x2, p, conformance_dir / "room_x2")
    assert max(errs) < 0.02, errs  # stated tolerance: 0.02 on tonemapped output
    rt = OnnxStep(p)
    frame = {n: np.ones((1, {"depth": 1, "motion": 2}.get(n, 3), 12, 16), np.float32) for n in rt.frame_inputs}
    frame["color"][0, :, 3, 3] = 1e6
    frame["color"][0, 0, 5, 5] = np.nan
    frame["color"][0, 1, 6, 6] = np.inf
    frame["normal"][0, :, 7, 7] = np.nan
    frame["motion"][0, :, 2, 2] = 1e5
    for _ in range(3):
        y = rt.step(frame, np.zeros((1, 2), np.float32), (32, 24))
        assert np.isfinite(y).all()


@pytest.mark.parametrize("name, onnx_name, scale", [
    ("affinity", "affinity_x1", 1), ("affinity", "affinity_x2", 2), ("unet_x1", "unet_x1", 1),
    ("unet_x2", "unet_x2", 2), ("small_x1", "small_x1", 1), ("base_x1", "base_x1", 1)])
def test_committed_onnx_files_match_their_checkpoints_over_8_frames_at_two_resolutions(name, onnx_name, scale,
                                                                                      render_sequence):
    """Every shipped models/checkpoints/*.onnx against the committed .pt it was exported from, on real renders at
    two sizes from the one file (what an engine loads is what the benches and tables measured)."""
    from pathlib import Path

    from rtdenoise.models.infer import load_model

    ckpt = Path(__file__).resolve().parents[1] / "models" / "checkpoints"
    model = load_model(ckpt / f"{name}.pt").eval()
    name = onnx_name
    meta = {p.key: p.value for p in onnx.load(str(ckpt / f"{name}.onnx")).metadata_props}
    assert float(meta["scale"]) == scale
    for size in [(32, 32), (48, 24)]:
        # the affinity graphs read reshade (A-SVGF's temporal gradients)
        seq = render_sequence("smoke", frames=8, output_size=size, scale=scale, reshade=name.startswith("affinity"))
        errs = _parity(model, ckpt / f"{name}.onnx", seq)
        assert len(errs) == 8 and max(errs) <= 1e-4, (name, size, errs)
