"""ONNX export of the classical filters (SVGF, A-SVGF with its per-pixel adaptive levels, ReLAX): history carried
explicitly, any resolution from one file, parity with the torch step over a recurrence on real renders at 1x and
2x (remodulated at output size), params as graph inputs or baked (CLI), float16, the graph loading where torch
cannot be imported."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import onnx
import pytest
import torch
from torch import nn

from rtdenoise.app.cli import main as cli_main
from rtdenoise.denoise import method as method_module
from rtdenoise.denoise.asvgf.adaptive_atrous import adaptive_atrous, dense_adaptive_atrous, level_count
from rtdenoise.denoise.common.modulation import demodulate
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.denoise.svgf.filter_moments import estimate_variance
from rtdenoise.denoise.svgf.reproject import temporal_accumulate
from rtdenoise.export.onnx_filters import FilterStep, _trace_export, export_filter, resolve_params, zeros_state
from rtdenoise.export.runtime import OnnxStep
from rtdenoise.metrics import tonemap
from rtdenoise.sequence import Sequence
from torchless import run_without_torch

METHODS = ["svgf", "asvgf", "relax"]
# stated, max abs on tonemapped output over the 4 frames of room_x1: the float16 graph vs the float32 torch step
# (measured 2026-12-13: SVGF 0.048, A-SVGF 0.054, ReLAX 0.0053), all of it the float16 I/O and history itself: the
# torch step run in float16 differs from float32 by the same amounts; the graph vs that float16 torch step
# (measured: 6.6e-3, 1.7e-4, 1.7e-3)
FP16_TOLERANCE = 0.08
FP16_PARITY = 0.02
# knobs moved per method: each changes room_x1's last frame by > 1e-2 tonemapped (measured on the torch step)
MOVED = {"svgf": {"sigma_l": 100.0, "sigma_n": 8.0, "alpha_color": 0.8},
         "asvgf": {"sigma_n": 8.0, "history_shrink_power": 0.0, "gradient_tolerance": 2.0},
         "relax": {"phi_luminance_diffuse": 20.0, "lobe_angle_fraction": 0.9, "normal_tolerance": 1.0}}
RENDER_SIZES = [(24, 20), (32, 28)]
# the conformance room (an independent renderer) carries reshade, not gradient_samples: A-SVGF's graph for it is the
# reshade one; the default (gradient_samples) graph is checked on project renders that have them
ROOM = {"asvgf": {"forward_gradients": False}}


def room_params(method: str):
    return resolve_params(method).replace(**ROOM.get(method, {}))


@pytest.fixture(autouse=True)
def one_thread():
    torch.set_num_threads(1)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """Factory: export (method, fp16, params overrides) once per module."""
    root, cache = tmp_path_factory.mktemp("onnx_filters"), {}

    def make(method: str, fp16: bool = False, scale: int = 1, **overrides) -> Path:
        key = (method, fp16, scale, tuple(sorted(overrides.items())))
        if key not in cache:
            torch.set_num_threads(1)
            p = resolve_params(method).replace(**overrides)
            name = "_".join([method, *(["fp16"] if fp16 else []), f"x{scale}", *(f"{k}{v}" for k, v in key[3])])
            cache[key] = export_filter(method, root / f"{name}.onnx", params=p, fp16=fp16, scale=scale)
        return cache[key]

    return make


def feed_of(f, names) -> dict[str, np.ndarray]:
    a = {n: getattr(f, n).numpy() for n in names}
    a["camera_to_world"] = f.camera.to_world.numpy()
    a["fov_x"] = f.camera.fov_x.numpy()
    a["frame_index"] = np.array([f.index], np.int64)  # ReLAX's prepass rotation; the others do not read it
    return a


def run_onnx(path: Path, seq: Sequence, names: list[str], **knobs) -> list[torch.Tensor]:
    """Tonemapped outputs of the graph over the sequence (its own state carried), knobs set when given."""
    rt = OnnxStep(path)
    rt.set_params(**knobs)
    out = []
    for f in seq.frames(channels=names, finite_gbuffers=False):
        y = rt.step(feed_of(f, names), f.jitter.numpy(), seq.meta.output_size)
        out.append(tonemap(torch.from_numpy(np.asarray(y, np.float32))))
    return out


def parity(method: str, path: Path, seq_dir: Path, params=None, **knobs) -> list[float]:
    """Max abs tonemapped error onnxruntime vs the torch step, per frame, carrying each one's own state."""
    seq = Sequence(seq_dir)
    p = resolve_params(method, params)
    if knobs:
        p = p.replace(**{k: torch.tensor(v) for k, v in knobs.items()})
    den = Denoiser(method, p)
    ref = [tonemap(o) for _, o, _ in den.run_sequence(seq)]
    got = run_onnx(path, seq, den.channels(seq), **knobs)
    return [(g - r).abs().max().item() for g, r in zip(got, ref)]


def asvgf_level_counts(seq_dir: Path) -> set[int]:
    """The a-trous level counts the torch A-SVGF step gave the hit pixels of a sequence."""
    seq = Sequence(seq_dir)
    impl, p = method_module("asvgf"), resolve_params("asvgf")
    names = impl.channels(seq.meta.contents, seq.channels)
    state, counts = None, set()
    for f in seq.frames(channels=names, finite_gbuffers=False):
        _, state = impl.step(f, state, p)
        counts |= set(state.level_count[f.depth > 0].tolist())
    return counts


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_filter_onnx_matches_torch_over_8_frames_at_two_resolutions(method, exported, render_sequence):
    path = exported(method)
    for size in RENDER_SIZES:
        seq = render_sequence("smoke", frames=8, output_size=size, scale=1, reshade=True, gradient_samples=True)
        if method == "asvgf":  # the default graph reads the forward-projected samples, not reshade
            assert "gradient_samples" in Denoiser(method).channels(Sequence(seq))
        contents = Sequence(seq).meta.contents
        assert contents.specular and contents.moving_camera  # ReLAX's specular path with virtual motion runs
        errs = parity(method, path, seq)
        assert len(errs) == 8 and max(errs) <= 1e-4, (method, size, errs)
        if method == "asvgf":  # the per-pixel level counts really vary (compacted levels: the dense test below)
            assert len(asvgf_level_counts(seq)) >= 3


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_filter_onnx_at_2x_matches_torch_with_output_size_factors(method, exported, render_sequence):
    """A scale-2 graph remodulates at output size with the factors accumulated there (factors_at_output, the
    default), as the torch step does when the sequence upscales: 8 frames at two input sizes from one file."""
    path = exported(method, scale=2)
    meta = {p.key: p.value for p in onnx.load(str(path)).metadata_props}
    assert meta["scale"] == "2" and json.loads(meta["state_layout"])["prev_factors"]["shape"][2:] == ["Ho", "Wo"]
    for w, h in RENDER_SIZES:
        seq = render_sequence("smoke", frames=8, output_size=(2 * w, 2 * h), scale=2, reshade=True,
                              gradient_samples=True)
        assert tuple(Sequence(seq).meta.input_size) == (w, h)
        errs = parity(method, path, seq)
        assert len(errs) == 8 and max(errs) <= 1e-4, (method, (w, h), errs)


@pytest.mark.slow
def test_relax_onnx_with_unscaled_nrd_radii_matches_torch(exported, render_sequence, conformance_dir):
    """radius_reference_height 0 with NRD's pre-pass radii (30 / 50 px; the default has the pre-pass off) and
    history-fix strides (7, 5, 4 px) at every size, so at these sizes the rounded pre-pass taps and the per-pixel
    strides really move (the default scales them by H / 1080, below a pixel here). Two resolutions from one file."""
    nrd = dict(radius_reference_height=0, prepass_radius_diffuse=30.0, prepass_radius_specular=50.0)
    p = resolve_params("relax").replace(**nrd)
    path = exported("relax", **nrd)
    for seq in (conformance_dir / "room_x1",
                render_sequence("smoke", frames=8, output_size=RENDER_SIZES[1], scale=1, reshade=True)):
        errs = parity("relax", path, seq, params=p)
        assert max(errs) <= 1e-4, (seq, errs)


@pytest.mark.parametrize("method", METHODS)
def test_filter_onnx_matches_torch_on_the_conformance_sequence(method, exported, conformance_dir):
    seq = Sequence(conformance_dir / "room_x1")
    names = Denoiser(method).channels(seq)
    if method == "asvgf":
        assert "reshade" in names  # the antilag path is exercised
    if method == "relax":
        assert {"specular", "specular_hitdist", "roughness"} <= set(names)
    errs = parity(method, exported(method, **ROOM.get(method, {})), conformance_dir / "room_x1",
                  params=room_params(method))
    assert max(errs) <= 1e-4, errs


@pytest.mark.slow
def test_asvgf_graph_fed_no_gradient_samples_equals_the_torch_step_without_gradients(exported, render_sequence):
    """gradient_samples is optional: an engine without them feeds zeros (no sample landed: lambda 0 everywhere),
    which is the torch step given neither gradient_samples nor reshade (no antilag)."""
    seq = Sequence(render_sequence("smoke", frames=8, output_size=RENDER_SIZES[0], scale=1, reshade=True,
                                   gradient_samples=True))
    names = [n for n in Denoiser("asvgf").channels(seq) if n not in ("gradient_samples", "reshade")]
    impl, p = method_module("asvgf"), resolve_params("asvgf")
    state, ref = None, []
    for f in seq.frames(channels=names, finite_gbuffers=False):
        out, state = impl.step(f, state, p)
        ref.append(tonemap(out))
    got = run_onnx(exported("asvgf"), seq, names)
    errs = [(g - r).abs().max().item() for g, r in zip(got, ref)]
    assert len(errs) == 8 and max(errs) <= 1e-4, errs


def test_asvgf_fixed_levels_still_export(exported, conformance_dir):
    path = exported("asvgf", adaptive_levels=False, **ROOM["asvgf"])
    meta = {p.key: p.value for p in onnx.load(str(path)).metadata_props}
    assert meta["exported_as"].startswith("adaptive_levels=false")
    errs = parity("asvgf", path, conformance_dir / "room_x1", params=room_params("asvgf").replace(adaptive_levels=False))
    assert max(errs) <= 1e-4, errs


def test_dense_adaptive_atrous_equals_the_compacted_levels(conformance_dir):
    """The graph's dense masked form of A-SVGF's per-pixel levels against the torch path (compacted where few
    pixels are active, dense-masked elsewhere), including which level feeds the history and the early exit."""
    seq = Sequence(conformance_dir / "room_x1")
    impl = method_module("asvgf")
    f = seq.frame(1, channels=impl.channels(seq.meta.contents, seq.channels), finite_gbuffers=False)
    p = impl.Params()
    demod = demodulate(f, p.max_radiance, p.albedo_eps, need_position=True, specular_in_albedo=p.specular_in_albedo)
    illum, moments, h, _, conf = temporal_accumulate(f, demod, None, p)
    illum, var = estimate_variance(illum, moments, h, demod.guide, p)
    counts = level_count(illum, var, demod.guide.hit, p)
    assert len(torch.unique(counts[demod.guide.hit > 0])) >= 3
    cases = [(counts, fb, sb) for fb in (-1, 0, 2, 4) for sb in (0.0, 0.12, 1.0)]
    cases.append((counts.clamp(max=1), 2, 0.12))  # no pixel reaches the feedback level: torch exits early
    for c, fb, sparse_below in cases:
        q = dataclasses.replace(p, sparse_below=sparse_below)
        want, want_fb, _ = adaptive_atrous(illum, var, demod.guide, q, c, fb)
        got, got_fb = dense_adaptive_atrous(illum, var, demod.guide, q, c, fb)
        torch.testing.assert_close(got, want, rtol=1e-5, atol=1e-6)
        torch.testing.assert_close(got_fb, want_fb, rtol=1e-5, atol=1e-6)
    assert torch.equal(dense_adaptive_atrous(illum, var, demod.guide, p, counts.clamp(max=1), 2)[1], illum)


def test_relax_graph_fed_no_split_equals_the_torch_step_without_specular(conformance_dir):
    """A scene without a diffuse/specular split (contents.specular false: the torch step filters colour - emission
    alone): the graph's computation (FilterStep, in torch) fed specular = 0 and diffuse = max(colour - emission, 0)
    gives the same output."""
    seq = Sequence(conformance_dir / "room_x1")
    impl, p = method_module("relax"), resolve_params("relax")
    names = impl.channels(seq.meta.contents.model_copy(update={"specular": False}), seq.channels)
    assert "specular" not in names and "diffuse" not in names
    step = FilterStep("relax", p).eval()
    w, h = seq.meta.input_size
    prev, state = zeros_state(step, 1, w, h), None
    for i in range(len(seq)):
        f = seq.frame(i, channels=names, finite_gbuffers=False)
        ref, state = impl.step(f, state, p)
        buf = {n: getattr(f, n) for n in step.frames if getattr(f, n) is not None}
        buf["diffuse"] = (buf["color"] - buf["emission"]).clamp_min(0)
        buf["specular"] = torch.zeros_like(buf["color"])
        buf["gradient_samples"] = torch.zeros_like(buf["color"])  # the room has none: confidence 1
        buf["specular_hitdist"] = torch.zeros_like(buf["depth"])
        knobs = [getattr(step, f"knob_{k}") for k in step.knobs]
        with torch.no_grad():
            out = step(*[buf[n] for n in step.frames], f.jitter, f.camera.to_world, f.camera.fov_x,
                       torch.tensor([f.index]), *knobs, *prev)
        prev = list(out[1:])
        assert (tonemap(out[0]) - tonemap(ref)).abs().max() <= 1e-6, i


@pytest.mark.parametrize("method", METHODS)
def test_filter_graph_passes_full_check_and_documents_its_state(method, exported):
    m = onnx.load(str(exported(method)))
    onnx.checker.check_model(m, full_check=True)
    meta = {p.key: p.value for p in m.metadata_props}
    assert meta["kind"] == "filter" and meta["method"] == method and meta["params_as_inputs"] == "true"
    state = json.loads(meta["state"])
    inputs = [i.name for i in m.graph.input]
    outputs = [o.name for o in m.graph.output]
    assert inputs == json.loads(meta["inputs"])  # every documented input is declared, in order
    assert outputs[0] == "output" and set(state.values()) == set(outputs[1:])
    assert set(state) <= set(inputs) and "prev_valid" in state
    layout = json.loads(meta["state_layout"])
    assert set(layout) == set(state) and all(v["meaning"] for v in layout.values())
    dims = {i.name: [d.dim_param or d.dim_value for d in i.type.tensor_type.shape.dim] for i in m.graph.input}
    for name, spec in layout.items():  # the documented shape is the declared one (symbolic H, W)
        assert [str(d).lower() if isinstance(d, str) else d for d in spec["shape"]][1:] == \
               [str(d).lower() if isinstance(d, str) else d for d in dims[name]][1:], name
    knobs = json.loads(meta["knobs"])
    assert set(knobs) == set(method_module(method).Params.knob_names()) and set(knobs) <= set(inputs)
    assert all(k["range"][0] <= k["default"] <= k["range"][1] and k["doc"] for k in knobs.values())
    settings = json.loads(meta["settings"])
    if method == "svgf":
        assert knobs["sigma_l"]["range"] == [0.1, 200.0] and settings["levels"] == 4
    if method == "asvgf":
        assert settings["adaptive_levels"] is True and meta["exported_as"].startswith("adaptive_levels=true")
        # the gradients come from the forward-projected samples: no re-rendered previous frame is needed
        assert "gradient_samples" in inputs and "reshade" not in inputs
        assert "gradient_samples" in json.loads(meta["optional_inputs"])
        reshade_graph = onnx.load(str(exported(method, **ROOM[method])))
        assert "reshade" in {i.name for i in reshade_graph.graph.input}
    if method == "relax":
        assert layout["prev_diffuse"]["shape"] == ["B", 9, "H", "W"] and "prev_specular" in layout
        assert "frame_index" in inputs and meta["frame_index"] and settings["atrous_iterations"] == 5
        # gradient_samples: the history confidence (zeros: confidence 1, the torch step without them)
        assert set(json.loads(meta["optional_inputs"])) == {"emission", "motion", "gradient_samples"}


@pytest.mark.parametrize("method", METHODS)
def test_params_as_inputs_change_the_output_without_reexport(method, exported, conformance_dir):
    seq = Sequence(conformance_dir / "room_x1")
    names = Denoiser(method).channels(seq)
    path = exported(method, **ROOM.get(method, {}))
    base = run_onnx(path, seq, names)[-1]
    for k, v in MOVED[method].items():
        assert (run_onnx(path, seq, names, **{k: v})[-1] - base).abs().max() > 1e-2, k
    # and a changed input equals the torch step with that value
    k, v = next(iter(MOVED[method].items()))
    errs = parity(method, path, conformance_dir / "room_x1", params=room_params(method), **{k: v})
    assert max(errs) <= 1e-4, (k, errs)
    with pytest.raises(ValueError):
        OnnxStep(path).set_params(**{k: 1e4})  # outside its range


def test_bake_params_through_the_cli(exported, conformance_dir, tmp_path, capsys):
    """``rtdenoise export --method svgf --bake-params``: no knob inputs, the same output as the params-as-inputs
    graph fed the same values, and a params YAML's non-default values are what gets baked."""
    seq = Sequence(conformance_dir / "room_x1")
    names = Denoiser("svgf").channels(seq)
    knob_names = set(method_module("svgf").Params.knob_names())
    moved = {"sigma_l": 100.0, "alpha_color": 0.8}
    params_file = tmp_path / "svgf.yaml"
    resolve_params("svgf").replace(**{k: torch.tensor(v) for k, v in moved.items()}).save_yaml(params_file)
    baked = tmp_path / "baked.onnx"
    baked_moved = tmp_path / "baked_moved.onnx"
    assert cli_main(["export", "--method", "svgf", "--bake-params", "--out", str(baked)]) == 0
    assert cli_main(["export", "--method", "svgf", "--params", str(params_file), "--bake-params",
                     "--out", str(baked_moved)]) == 0
    assert "exported" in capsys.readouterr().out
    for path in (baked, baked_moved):
        m = onnx.load(str(path))
        assert not knob_names & {i.name for i in m.graph.input}
        assert {p.key: p.value for p in m.metadata_props}["params_as_inputs"] == "false"
        onnx.checker.check_model(m, full_check=True)
    inputs_graph = exported("svgf")
    default_in = run_onnx(inputs_graph, seq, names)
    moved_in = run_onnx(inputs_graph, seq, names, **moved)
    default_baked = run_onnx(baked, seq, names)
    moved_baked = run_onnx(baked_moved, seq, names)
    assert max((a - b).abs().max().item() for a, b in zip(default_baked, default_in)) <= 1e-5
    assert max((a - b).abs().max().item() for a, b in zip(moved_baked, moved_in)) <= 1e-5
    assert (moved_baked[-1] - default_baked[-1]).abs().max() > 1e-2  # the YAML's values were baked in


class _Branchy(nn.Module):
    """A step whose Python branch on a tensor value a trace would freeze."""

    def input_names(self):
        return ["x"]

    def output_names(self):
        return ["y"]

    def dynamic_axes(self):
        return {"x": {2: "h", 3: "w"}, "y": {2: "h", 3: "w"}}

    def forward(self, x):
        return x * 2 if bool(x.sum() > 0) else x


def test_trace_export_refuses_a_data_dependent_python_branch(tmp_path):
    with pytest.raises(RuntimeError, match="constants of the example input"):
        _trace_export(_Branchy(), (torch.ones(1, 1, 4, 4),), tmp_path / "branchy.onnx", 18)
    assert not (tmp_path / "branchy.onnx").exists()


@pytest.mark.parametrize("method", METHODS)
def test_filter_onnx_runs_in_a_process_that_cannot_import_torch(method, exported):
    run_without_torch(f"""
rt = runtime.OnnxStep({str(exported(method))!r})
rng = np.random.default_rng(0)
h, w = 20, 30
# a wall at view depth 2 in front of a camera at the origin (Mitsuba: +z forward, u = 0.5 - (x / z) k)
k = 1 / (2 * np.tan(np.radians(50.0) / 2))
v, u = np.meshgrid((np.arange(h) + 0.5) / h, (np.arange(w) + 0.5) / w, indexing='ij')
pos = np.stack([(0.5 - u) * 2 / k, (0.5 - v) * 2 / (k * w / h), np.full_like(u, 2.0)])[None]
frame = {{n: rng.random((1, c, h, w)) for n, c in rt.input_channels.items() if n in rt.frame_inputs}}
frame.update({{'normal': np.broadcast_to([[[[0.0]], [[0.0]], [[-1.0]]]], (1, 3, h, w)),
              'depth': np.full((1, 1, h, w), 2.0), 'position': pos, 'motion': np.zeros((1, 2, h, w)),
              'camera_to_world': np.eye(4)[None], 'fov_x': np.array([50.0])}})
if 'reshade' in frame:
    frame['reshade'] = frame['color']  # a static scene: A-SVGF's gradients are 0 and keep the history
if 'gradient_samples' in frame:
    frame['gradient_samples'] = np.zeros_like(frame['gradient_samples'])  # no gradient sample: lambda 0
for _ in range(3):
    y = rt.step(frame, np.zeros((1, 2)), (w, h))
assert y.shape == (1, 3, h, w) and np.isfinite(y).all()
assert all(np.isfinite(s).all() for s in rt.state.values())
history = rt.state['prev_history'] if 'prev_history' in rt.state else rt.state['prev_diffuse'][:, 8:9]
assert float(history.max()) == 3.0, float(history.max())
""")


def extreme_frame(rt: OnnxStep, h: int = 12, w: int = 16) -> dict[str, np.ndarray]:
    """Every frame input of the graph, plausible, with 1e6 fireflies, NaN and Inf in the radiance and bad
    G-buffer pixels."""
    frame = {n: np.full((1, c, h, w), 0.5) for n, c in rt.input_channels.items() if n in rt.frame_inputs}
    frame.update(depth=np.ones((1, 1, h, w)), position=np.zeros((1, 3, h, w)), motion=np.zeros((1, 2, h, w)),
                 normal=np.broadcast_to(np.array([0.0, 0.0, 1.0]).reshape(1, 3, 1, 1), (1, 3, h, w)).copy(),
                 camera_to_world=np.eye(4)[None], fov_x=np.array([50.0]))
    for n in ("color", "diffuse", "specular", "reshade", "gradient_samples"):
        if n in frame:
            frame[n][0, :, 3, 3] = 1e6
            frame[n][0, 0, 5, 5] = np.nan
            frame[n][0, 1, 6, 6] = np.inf
    frame["normal"][0, :, 7, 7] = np.nan
    frame["depth"][0, 0, 8, 8] = np.inf
    frame["motion"][0, :, 2, 2] = 1e5
    return frame


@pytest.mark.parametrize("method", METHODS)
def test_fp16_filter_export_is_close_and_finite_at_extremes(method, exported, conformance_dir):
    p = exported(method, fp16=True, **ROOM.get(method, {}))
    errs = parity(method, p, conformance_dir / "room_x1", params=room_params(method))
    assert max(errs) < FP16_TOLERANCE, errs
    seq = Sequence(conformance_dir / "room_x1")
    den = Denoiser(method, room_params(method))
    ref16 = [tonemap(o.float()) for _, o, _ in den.run_sequence(seq, dtype=torch.float16)]
    got = run_onnx(p, seq, den.channels(seq))
    assert max((g - r).abs().max().item() for g, r in zip(got, ref16)) < FP16_PARITY
    rt = OnnxStep(p)
    frame = extreme_frame(rt)
    for _ in range(3):
        y = rt.step(frame, np.zeros((1, 2)), (16, 12))
        assert np.isfinite(y).all()
        assert all(np.isfinite(v).all() for v in rt.state.values())
