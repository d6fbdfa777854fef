"""ONNX export of the classical filters: one frame step of SVGF, A-SVGF or ReLAX with the history as explicit I/O.

The pure ``step(frame, state, params)`` of :mod:`rtdenoise.denoise` takes dataclasses and ``state=None`` on the
first frame. A graph takes flat tensors, so this module is the adapter: it flattens the state dataclass into named
tensors (``prev_<name>`` in, ``next_<name>`` out: ``prev_depth`` is last frame's depth, and ``depth`` is this frame's
input), rebuilds the dataclasses from them inside the graph,
and replaces ``state=None`` by a ``prev_valid`` flag (B, 1, 1, 1): both the first-frame and the temporal result are
computed and ``where(prev_valid > 0.5, temporal, first)`` picks one, so ONE graph serves the first frame, camera cuts
and later frames, and garbage in an invalid history can never leak (where, not a blend: 0 * NaN is NaN).

The filters' passes are reused as they are; what the torch steps decide on the host is done branch-free, with
identical results (tested): SVGF's variance estimate and ReLAX's history fix and variance skip work in Python when
no pixel is young (``bool(young.any())``); here they take ``shortcut=False`` and always run, ``where`` selecting.
A-SVGF's per-pixel adaptive level count compacts the active pixels into lists of data-dependent length on the
torch path; here it is the dense masked form (:func:`rtdenoise.denoise.asvgf.adaptive_atrous.dense_adaptive_atrous`:
every level for all pixels, each pixel keeping level i's result where its count exceeds i), equal to it.
The camera inverse (``torch.linalg.inv``, no ONNX op) is translated to a closed-form 4x4 cofactor inverse.

Params: knobs (continuous) are graph inputs by default, 0-dim float32 named as in the params dataclass, so an engine
slider changes them without re-export; ``bake=True`` makes them constants. Settings (level counts, switches, the
history cap) are Python values and are always baked: a different level count is a different graph.

Export path: TorchScript tracing (``torch.onnx.export(..., dynamo=False)``, ~10-25 s a graph here) by default;
``dynamo=True`` is the torch.export path (2-3 min a graph). A trace records Python values computed from tensors as
constants, so :func:`export_filter` fails on any TracerWarning outside a short list of size tests that hold for
every H, W >= 4 (``TRACE_OK``), and the parity tests run two resolutions from one file.

Output: the filters work at input (render) size; the graph's ``output`` has the input's size. Upscaling to a larger
display size is the caller's (``rtdenoise denoise`` applies the same jitter-aware bicubic as the torch path).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import linecache
import math
import warnings
from pathlib import Path

import torch
from torch import Tensor, nn

import rtdenoise
from rtdenoise.denoise import method as method_module
from rtdenoise.denoise.asvgf.adaptive_atrous import dense_adaptive_atrous, level_count
from rtdenoise.denoise.asvgf.gradients import gradient_lambda
from rtdenoise.denoise.common.color import luminance
from rtdenoise.denoise.common.inputs import factors_of, prepare, with_factors
from rtdenoise.denoise.common.remodulation import fresh_state, supersample_factors
from rtdenoise.denoise.common.precision import storer
from rtdenoise.denoise.common.reproject import PrevGeometry
from rtdenoise.denoise.relax.demodulate import factors_of as relax_factors_of, split as relax_split
from rtdenoise.denoise.relax.step import finish as relax_finish, prepass_signals
from rtdenoise.denoise.relax.temporal import fresh, temporal as relax_temporal
from rtdenoise.denoise.svgf.atrous import atrous
from rtdenoise.denoise.svgf.filter_moments import estimate_variance
from rtdenoise.denoise.svgf.modulate import modulate
from rtdenoise.denoise.svgf.reproject import sample_moments, temporal_accumulate
from rtdenoise.frame import Camera, Frame

from .onnx_network import EXPORT_FORMAT, EXPORT_VERSION

EXPORTABLE = ("svgf", "asvgf", "relax")
# Frame buffers every filter graph reads (format-v1 names); the optional ones may be fed as zeros, which gives the
# same result as the torch step without them (emission 0 adds nothing, specular_albedo 0 leaves the albedo factor).
FRAME_INPUTS = ("color", "albedo", "specular_albedo", "emission", "normal", "depth", "position", "motion")
OPTIONAL_INPUTS = ("albedo", "specular_albedo", "emission", "motion")
# ReLAX reads the diffuse/specular split, their hit distances and roughness. Only emission and motion may be zeros:
# a missing albedo, roughness or hit distance means 1 on the torch path, not 0.
RELAX_FRAME_INPUTS = ("color", "albedo", "specular_albedo", "emission", "normal", "depth", "position", "motion",
                      "roughness", "diffuse", "specular", "diffuse_hitdist", "specular_hitdist")
RELAX_OPTIONAL = ("emission", "motion")
FRAME_CHANNELS = {"depth": 1, "motion": 2, "roughness": 1, "diffuse_hitdist": 1, "specular_hitdist": 1}
CAMERA_INPUTS = ("camera_to_world", "fov_x")
# state tensor -> (channels or shape tag, meaning); "img" tensors are (B, C, H, W) at input size
SVGF_STATE = {
    "illumination": (3, "demodulated colour history: the feedback a-trous level's output (linear, / albedo)"),
    "moments": (2, "temporally integrated (L, L^2) of the new samples' luminance"),
    "history": (1, "history length h in frames (1 after a reset, capped at max_history)"),
    "depth": (1, "this frame's sanitised depth (0 on background): the next frame's reprojection test"),
    "normal": (3, "this frame's sanitised normal (0 on background)"),
    "hit": (1, "1 where the pixel hit a surface with finite G-buffers, else 0"),
    "factors": (7, "supersampled remodulation factors (denoise/common/remodulation.py): albedo factor 0:3, emission "
                   "3:6, frame count 6:7"),
}
ASVGF_STATE = {**SVGF_STATE, "luminance": (1, "luminance of this frame's sanitised noisy colour (gradient baseline)")}
RELAX_STATE = {
    "diffuse": (9, "diffuse history, packed: slow colour 0:3 and fast colour 3:6 (demodulated by NRD's diffuse "
                   "factor, linear), luminance moments (L, L^2) 6:8, history length 8:9; the clamped temporal "
                   "result (after history fix and clamp, before anti-firefly and the a-trous)"),
    "specular": (9, "the same for the specular signal (slow/fast history capped at max_accumulated_frames_specular "
                    "/ fast_history_frames)"),
    "depth": SVGF_STATE["depth"],
    "normal": SVGF_STATE["normal"],
    "hit": SVGF_STATE["hit"],
    "factors": (10, "supersampled remodulation factors (denoise/common/remodulation.py): NRD diffuse factor 0:3, "
                    "specular factor 3:6, emission 6:9, frame count 9:10"),
}
TAIL_STATE = {
    "jitter": ("(B, 2)", "this frame's jitter (input pixels)"),
    "camera_to_world": ("(B, 4, 4)", "this frame's camera-to-world, float64 (Mitsuba convention)"),
    "fov_x": ("(B,)", "this frame's horizontal field of view, degrees, float64"),
}
FRAME_INDEX_DOC = ("ReLAX: this frame's number (B,) int64, seeds the prepass's per-pixel kernel rotation (the torch "
                   "step uses Frame.index, the frame's position in its sequence)")
# TracerWarnings whose traced constant is right for every input the graph accepts (H, W >= 4): a size test on
# image axes (gbuffer fwidth: axis length < 2), a channel-count test (reprojection: object id packed or not), and
# ReLAX's "pre-pass off" test on its radius setting scaled by H / radius_reference_height (its sign is the
# setting's at every H), and the supersampled factors' channel-count test (fixed per graph)
TRACE_OK = ("if n < 2:", "if v.shape[1] > nh + 5:", "if radius <= 0:",
            "if previous is None or previous.shape[1] != factors.shape[1] + 1:")


def image_state(method: str, supersample_factors: bool = True) -> dict[str, tuple[int, str]]:
    """State tensors of size (B, C, H, W): name -> (C, meaning); ``factors`` only with ``supersample_factors``."""
    img = {"svgf": SVGF_STATE, "asvgf": ASVGF_STATE, "relax": RELAX_STATE}[method]
    return img if supersample_factors else {k: v for k, v in img.items() if k != "factors"}


# --- the camera inverse as ONNX ops ------------------------------------------------------------------------

def _det3(rows, cols):
    """3x3 determinant of m[rows][cols] (Leibniz) as a list of (sign, (i, j, k) flat indices into a 4x4)."""
    terms = []
    for perm in itertools.permutations(range(3)):
        inversions = sum(perm[a] > perm[b] for a in range(3) for b in range(a + 1, 3))
        terms.append(((-1) ** inversions, tuple(4 * rows[r] + cols[perm[r]] for r in range(3))))
    return terms


def _adjugate_det(m, mul, add, sub, neg):
    """Adjugate (16 entries, row-major, adj[i][j] = cof[j][i]) and determinant of a 4x4 given as its 16 entries
    ``m`` (row-major), built with the given ops (onnxscript values or TorchScript graph values)."""

    def cofactor(i, j):
        rows = [r for r in range(4) if r != i]
        cols = [c for c in range(4) if c != j]
        acc = None
        for sign, (p, q, r) in _det3(rows, cols):
            t = mul(mul(m[p], m[q]), m[r])
            if acc is None:
                acc = t if sign > 0 else neg(t)
            else:
                acc = add(acc, t) if sign > 0 else sub(acc, t)
        return acc if (i + j) % 2 == 0 else neg(acc)

    cof = [[cofactor(i, j) for j in range(4)] for i in range(4)]
    det = add(add(mul(m[0], cof[0][0]), mul(m[1], cof[0][1])), add(mul(m[2], cof[0][2]), mul(m[3], cof[0][3])))
    return [cof[j][i] for i in range(4) for j in range(4)], det


def _onnx_inverse4(a):
    """Translation of aten.linalg_inv for (B, 4, 4) (torch.export path): adjugate / determinant."""
    from onnxscript import opset18 as op

    flat = op.Reshape(a, op.Constant(value_ints=[-1, 16]))
    one = op.Constant(value_ints=[1])
    m = [op.Slice(flat, op.Constant(value_ints=[k]), op.Constant(value_ints=[k + 1]), one) for k in range(16)]
    adj, det = _adjugate_det(m, op.Mul, op.Add, op.Sub, op.Neg)
    return op.Reshape(op.Div(op.Concat(*adj, axis=1), det), op.Shape(a))


def _onnx_tan(x):
    """aten.tan as sin / cos (torch.export path): onnxruntime has no float64 Tan kernel (see :func:`_ts_tan`)."""
    from onnxscript import opset18 as op

    return op.Div(op.Sin(x), op.Cos(x))


def _ts_inverse4(g, a):
    """The same translation as a TorchScript-exporter symbolic for aten::linalg_inv."""

    def const(v):
        return g.op("Constant", value_t=torch.tensor(v, dtype=torch.int64))

    flat = g.op("Reshape", a, const([-1, 16]))
    m = [g.op("Slice", flat, const([k]), const([k + 1]), const([1])) for k in range(16)]
    adj, det = _adjugate_det(m, lambda x, y: g.op("Mul", x, y), lambda x, y: g.op("Add", x, y),
                             lambda x, y: g.op("Sub", x, y), lambda x: g.op("Neg", x))
    return g.op("Reshape", g.op("Div", g.op("Concat", *adj, axis_i=1), det), g.op("Shape", a))


def _ts_deg2rad(g, x):
    """aten::deg2rad (no TorchScript symbolic): x * (pi / 180), the constant in x's dtype as torch multiplies."""
    k = g.op("Constant", value_t=torch.tensor(math.pi / 180, dtype=torch.float64))
    return g.op("Mul", x, g.op("CastLike", k, x))


def _ts_tan(g, x):
    """aten::tan as sin / cos: onnxruntime has no float64 Tan kernel, and the cameras' tangents are float64
    (1-ulp differences from torch's tan, 1e-16 relative: below what the float32 results can see)."""
    return g.op("Div", g.op("Sin", x), g.op("Cos", x))


def _ts_frac(g, x):
    """aten::frac (no TorchScript symbolic): x - trunc(x), trunc(x) = sign(x) floor(|x|) (both exact)."""
    return g.op("Sub", x, g.op("Mul", g.op("Sign", x), g.op("Floor", g.op("Abs", x))))


# --- the adapter: tensors <-> dataclasses ------------------------------------------------------------------

def _ok(valid: Tensor, like: Tensor) -> Tensor:
    """prev_valid (B, 1, 1, 1) > 0.5 shaped to broadcast against ``like``."""
    return (valid > 0.5).reshape(valid.shape[0], *([1] * (like.dim() - 1)))


def state_from_tensors(method: str, t: dict[str, Tensor], camera: Camera, valid: Tensor):
    """The method's State dataclass from the flat ``prev_*`` tensors (names without the prefix).

    Where ``valid`` is 0 the previous camera is replaced by the current one, so the inverse inside reprojection is
    never taken of an engine's zero-filled matrix (the temporal result is discarded there anyway).
    """
    prev_cam = Camera(torch.where(_ok(valid, camera.to_world), t["camera_to_world"], camera.to_world),
                      torch.where(_ok(valid, camera.fov_x), t["fov_x"], camera.fov_x), camera.near, camera.far)
    prev = PrevGeometry(t["depth"], t["normal"], t["hit"], t["jitter"], prev_cam)
    impl = method_module(method)
    factors = t.get("factors")
    if method == "relax":
        return impl.State(t["diffuse"], t["specular"], prev, factors)
    base = dict(illumination=t["illumination"], moments=t["moments"], history=t["history"], prev=prev,
                factors=factors)
    if method == "asvgf":
        return impl.State(**base, luminance=t["luminance"])
    return impl.State(**base)


def tail_state(frame: Frame) -> dict[str, Tensor]:
    # + 0.0: an output that is an input unchanged would make the exporter name the input after the output
    return dict(jitter=frame.jitter + 0.0, camera_to_world=frame.camera.to_world + 0.0,
                fov_x=frame.camera.fov_x + 0.0)


def relax_step(frame: Frame, state, valid: Tensor, params) -> tuple[Tensor, dict[str, Tensor]]:
    """One ReLAX step, branch-free in ``valid``: ``rtdenoise.denoise.relax.step`` with both signal paths, the
    temporal packs where ``valid`` else the first frame's (``fresh``), and ``finish(..., shortcut=False)``."""
    s = relax_split(frame, params.max_radiance)
    diff, spec = prepass_signals(frame, s, params)
    d_t, s_t = relax_temporal(frame, s, diff, spec, state, params)
    ok = _ok(valid, d_t)
    d_pack, s_pack = torch.where(ok, d_t, fresh(diff)), torch.where(ok, s_t, fresh(spec))
    prev_factors = None
    if params.supersample_factors:  # no history: this frame's factors, count 1 (as the torch step's None)
        cur = relax_factors_of(s)
        prev_factors = torch.where(ok, state.factors.to(cur.dtype), fresh_state(cur))
    out, st = relax_finish(frame, s, d_pack, s_pack, params, shortcut=False, prev_factors=prev_factors)
    new = {"diffuse": st.diffuse, "specular": st.specular, "depth": st.prev.depth, "normal": st.prev.normal,
           "hit": st.prev.hit}
    if st.factors is not None:
        new["factors"] = st.factors
    return out, new | tail_state(frame)


def filter_step(method: str, frame: Frame, state, valid: Tensor, params) -> tuple[Tensor, dict[str, Tensor]]:
    """One SVGF / A-SVGF / ReLAX step, branch-free in ``valid``; returns (output, new state tensors).

    Same passes and order as ``rtdenoise.denoise.<method>.step`` (reproject + temporal, variance, a-trous,
    modulate); the first-frame result (no temporal work) is selected where ``valid`` is 0. A-SVGF with
    ``adaptive_levels`` runs its per-pixel level counts in the dense masked form (equal to the compacted one).
    """
    if method == "relax":
        return relax_step(frame, state, valid, params)
    prep = prepare(frame, params.max_radiance, params.albedo_eps, need_position=True,
                   specular_in_albedo=params.specular_in_albedo)
    lam_prev = None
    if method == "asvgf":
        lam_prev = gradient_lambda(frame.reshade, state.luminance.to(prep.cdt), state.prev, params,
                                   params.max_radiance)
    illum_t, moments_t, h_t, _, conf_t = temporal_accumulate(frame, prep, state, params, lam_prev)
    ok = _ok(valid, illum_t)
    illum = torch.where(ok, illum_t, prep.illumination)
    moments = torch.where(ok, moments_t, sample_moments(prep.illumination))
    h = torch.where(ok, h_t, torch.ones_like(h_t))
    illum, variance = estimate_variance(illum, moments, h, prep.guide, params, shortcut=False)  # branch-free
    if method == "asvgf" and params.adaptive_levels:
        counts = level_count(illum, variance, prep.guide.hit, params)
        filtered, feedback = dense_adaptive_atrous(illum, variance, prep.guide, params, counts, params.feedback_level)
    else:
        filtered, feedback = atrous(illum, variance, prep.guide, params, params.levels, params.feedback_level)
    store = storer(prep.dtype)
    g = prep.guide
    new = {"illumination": store(feedback), "moments": store(moments), "history": store(h),
           "depth": store(g.depth), "normal": store(g.normal), "hit": store(g.hit)}
    if params.supersample_factors:  # no history: this frame's factors, count 1 (as the torch step's None)
        cur = factors_of(prep)
        prev = torch.where(ok, state.factors.to(cur.dtype), fresh_state(cur))
        factors, new["factors"] = supersample_factors(cur, prev, frame.motion,
                                                      torch.where(ok, conf_t, torch.zeros_like(conf_t)),
                                                      g.hit, params.factor_alpha, params.factor_box_sigma)
        new["factors"] = store(new["factors"])
        prep = with_factors(prep, factors)
    out = store(modulate(filtered, prep, params.albedo_eps))  # clamped to the storage dtype's range
    if method == "asvgf":
        new["luminance"] = store(luminance(prep.color))
    return out, new | tail_state(frame)


# --- the graph ---------------------------------------------------------------------------------------------

def frame_inputs(method: str) -> list[str]:
    if method == "relax":
        return list(RELAX_FRAME_INPUTS)
    return list(FRAME_INPUTS) + (["reshade"] if method == "asvgf" else [])


def extra_inputs(method: str) -> list[str]:
    """Per-frame inputs after the camera: ReLAX's frame number (its prepass rotation hash)."""
    return ["frame_index"] if method == "relax" else []


def optional_inputs(method: str) -> list[str]:
    return list(RELAX_OPTIONAL if method == "relax" else OPTIONAL_INPUTS)


def state_names(method: str, supersample_factors: bool = True) -> list[str]:
    return list(image_state(method, supersample_factors)) + list(TAIL_STATE)


def check_exportable(method: str, params) -> None:
    if method not in EXPORTABLE:
        raise NotImplementedError(f"ONNX export of {method!r} is not implemented (exportable: {', '.join(EXPORTABLE)})")
    if getattr(params, "use_object_id", False):
        raise ValueError("use_object_id is not exported (the graph has no object_id input)")


class FilterStep(nn.Module):
    """A classical filter as a flat-tensor function (what the ONNX graph is).

    forward(*frame inputs, jitter, camera_to_world, fov_x, [frame_index], [*knobs], *prev_state, prev_valid)
    -> (output, *next_state, next_valid). Knobs are inputs unless ``bake``; then they are buffers (constants in the graph).
    """

    def __init__(self, method: str, params, bake: bool = False):
        super().__init__()
        check_exportable(method, params)
        self.method, self.bake = method, bake
        self.frames = frame_inputs(method)
        self.extra = extra_inputs(method)
        self.knobs = list(params.knob_names())
        self.settings = {k: getattr(params, k) for k in params.setting_names()}
        self.state = state_names(method, params.supersample_factors)
        self.impl = method_module(method)
        for k in self.knobs:
            self.register_buffer(f"knob_{k}", torch.as_tensor(getattr(params, k)).detach().float().clone())

    def input_names(self) -> list[str]:
        return (self.frames + ["jitter", *CAMERA_INPUTS] + self.extra + ([] if self.bake else self.knobs)
                + [f"prev_{s}" for s in self.state] + ["prev_valid"])

    def output_names(self) -> list[str]:
        return ["output", *[f"next_{s}" for s in self.state], "next_valid"]

    def image_outputs(self) -> list[str]:
        """Outputs of size (B, C, H, W) (dynamic H and W)."""
        return ["output", *[f"next_{s}" for s in image_state(self.method, self.settings["supersample_factors"])]]

    def forward(self, *args: Tensor):
        it = iter(args)
        buffers = {n: next(it) for n in self.frames}
        jitter, to_world, fov = next(it), next(it), next(it)
        extra = {n: next(it) for n in self.extra}
        knobs = {k: getattr(self, f"knob_{k}") if self.bake else next(it) for k in self.knobs}
        prev = {s: next(it) for s in self.state}
        valid = next(it)
        params = self.impl.Params(**knobs, **self.settings)
        cam = Camera(to_world, fov, torch.zeros_like(fov), torch.zeros_like(fov))
        # ReLAX's prepass hashes Frame.index * 0.61803 in float64: an int64 frame number cast to float64 is exact
        index = extra["frame_index"].to(torch.float64) if "frame_index" in extra else 0
        frame = Frame(**buffers, jitter=jitter, camera=cam, index=index)
        state = state_from_tensors(self.method, prev, cam, valid)
        out, new = filter_step(self.method, frame, state, valid, params)
        return (out, *[new[s] for s in self.state], torch.ones_like(valid))


def example_inputs(step: FilterStep, w: int, h: int, dtype=torch.float32) -> tuple[Tensor, ...]:
    """A plausible frame (a tilted plane) and a zero history of size (w, h), in the graph's input order."""
    g = torch.Generator().manual_seed(0)
    t = {n: torch.rand(1, FRAME_CHANNELS.get(n, 3), h, w, generator=g) for n in step.frames}
    t["depth"] = t["depth"] + 1.0
    t["normal"] = torch.nn.functional.normalize(t["normal"] + 0.5, dim=1)
    t = {n: v.to(dtype) for n, v in t.items()}
    to_world = torch.eye(4, dtype=torch.float64)[None]
    fov = torch.tensor([50.0], dtype=torch.float64)
    extra = [torch.zeros(1, dtype=torch.int64) for _ in step.extra]
    knobs = [torch.as_tensor(getattr(step, f"knob_{k}")).clone() for k in ([] if step.bake else step.knobs)]
    prev = [zeros_state(step.method, s, 1, w, h, dtype) for s in step.state]
    return (*[t[n] for n in step.frames], torch.zeros(1, 2, dtype=dtype), to_world, fov, *extra, *knobs, *prev,
            torch.zeros(1, 1, 1, 1, dtype=dtype))


def zeros_state(method: str, name: str, b: int, w: int, h: int, dtype=torch.float32) -> Tensor:
    """The reset value of state tensor ``name`` (what an engine feeds with prev_valid = 0)."""
    img = image_state(method)
    if name in img:
        return torch.zeros(b, img[name][0], h, w, dtype=dtype)
    if name == "jitter":
        return torch.zeros(b, 2, dtype=dtype)
    if name == "camera_to_world":
        return torch.eye(4, dtype=torch.float64).expand(b, 4, 4).clone()
    return torch.full((b,), 50.0, dtype=torch.float64)


def state_layout(method: str, dtype: str, supersample_factors: bool = True) -> dict[str, dict]:
    """Per state input: shape with symbolic B/H/W, dtype, meaning (metadata ``state_layout``)."""
    img = image_state(method, supersample_factors)
    out = {f"prev_{k}": {"shape": ["B", c, "H", "W"], "dtype": dtype, "meaning": m} for k, (c, m) in img.items()}
    out["prev_jitter"] = {"shape": ["B", 2], "dtype": dtype, "meaning": TAIL_STATE["jitter"][1]}
    out["prev_camera_to_world"] = {"shape": ["B", 4, 4], "dtype": "float64", "meaning": TAIL_STATE["camera_to_world"][1]}
    out["prev_fov_x"] = {"shape": ["B"], "dtype": "float64", "meaning": TAIL_STATE["fov_x"][1]}
    out["prev_valid"] = {"shape": ["B", 1, 1, 1], "dtype": dtype, "meaning": "1: prev_* hold the previous frame; "
                         "0: first frame / camera cut (history ignored)"}
    return out


def resolve_params(method: str, params=None):
    """Params object from None (defaults), a YAML path or an object (as given: A-SVGF keeps adaptive_levels)."""
    impl = method_module(method)
    if params is None:
        return impl.Params()
    if isinstance(params, (str, Path)):
        return impl.Params.load_yaml(params)
    return params


def _basic_optimise(path: Path) -> None:
    """Constant folding and redundant-node elimination by onnxruntime's *basic* level (standard ONNX ops only, no
    hardware-specific fusions), in place. The unoptimised export of SVGF has ~30k nodes (18 MB), mostly shape
    arithmetic; onnxscript's optimiser needs >10 min for it here, onnxruntime's basic pass seconds."""
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_BASIC
    tmp = path.with_suffix(".opt.onnx")
    opts.optimized_model_filepath = str(tmp)
    ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    tmp.replace(path)


def _dynamic_image_inputs(step: FilterStep, ex: tuple[Tensor, ...]) -> list[str]:
    return [n for n, a in zip(step.input_names(), ex) if a.dim() == 4 and n != "prev_valid"]


def _trace_export(step: FilterStep, ex: tuple[Tensor, ...], out: Path, opset: int) -> None:
    """torch.onnx.export through TorchScript tracing, H and W dynamic; fails on a TracerWarning not in TRACE_OK
    (a Python value taken from a tensor would be a constant of the example input in the graph). The symbolics for
    linalg_inv, deg2rad, frac and tan are registered process-wide (the TorchScript exporter has no per-call table)."""
    torch.onnx.register_custom_op_symbolic("aten::linalg_inv", _ts_inverse4, opset)
    torch.onnx.register_custom_op_symbolic("aten::deg2rad", _ts_deg2rad, opset)
    torch.onnx.register_custom_op_symbolic("aten::frac", _ts_frac, opset)
    torch.onnx.register_custom_op_symbolic("aten::tan", _ts_tan, opset)
    hw = {2: "h", 3: "w"}
    dyn = {n: hw for n in _dynamic_image_inputs(step, ex)} | {n: hw for n in step.image_outputs()}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        torch.onnx.export(step, ex, str(out), dynamo=False, opset_version=opset, input_names=step.input_names(),
                          output_names=step.output_names(), dynamic_axes=dyn)
    bad = []
    for w in caught:
        if issubclass(w.category, torch.jit.TracerWarning):
            line = linecache.getline(w.filename, w.lineno).strip()
            if line not in TRACE_OK:
                bad.append(f"{w.filename}:{w.lineno}: {line}  ({str(w.message).split('.')[0]})")
    if bad:
        out.unlink(missing_ok=True)
        raise RuntimeError("the traced ONNX graph would hold constants of the example input:\n  " + "\n  ".join(bad)
                           + "\nmake the code branch-free (torch.where) or add the line to TRACE_OK if it holds "
                             "for every input size")


def _dynamo_export(step: FilterStep, ex: tuple[Tensor, ...], out: Path, opset: int) -> None:
    """torch.onnx.export through torch.export (2-3 min a graph here, against ~10-25 s traced)."""
    hh, ww = torch.export.Dim("h", min=4, max=8192), torch.export.Dim("w", min=4, max=8192)
    img = set(_dynamic_image_inputs(step, ex))
    dyn = tuple({2: hh, 3: ww} if n in img else None for n in step.input_names())
    torch.onnx.export(step, ex, str(out), dynamo=True, opset_version=opset, dynamic_shapes=(dyn,),
                      input_names=step.input_names(), output_names=step.output_names(), external_data=False,
                      optimize=False,  # onnxscript's rewriter takes >10 min on these graphs; ORT's basic pass below
                      custom_translation_table={torch.ops.aten.linalg_inv.default: _onnx_inverse4,
                                                torch.ops.aten.tan.default: _onnx_tan})


def _restore_inputs(path: Path, step: FilterStep, ex: tuple[Tensor, ...]) -> None:
    """Declare every documented input, in order: tracing drops inputs the graph does not read (SVGF never reads
    ``prev_fov_x``: its reprojection uses only the previous camera's depth). An engine feeds them all."""
    import onnx
    import onnx.helper

    m = onnx.load(str(path))
    have = {i.name: i for i in m.graph.input}
    names = step.input_names()
    if list(have) == names:
        return
    img = set(_dynamic_image_inputs(step, ex))
    ins = []
    for n, a in zip(names, ex):
        if n in have:
            ins.append(have[n])
            continue
        shape = [*a.shape[:2], "h", "w"] if n in img else list(a.shape)
        elem = onnx.helper.np_dtype_to_tensor_dtype(a.numpy().dtype)
        ins.append(onnx.helper.make_tensor_value_info(n, elem, shape))
    del m.graph.input[:]
    m.graph.input.extend(ins)
    onnx.save(m, str(path))


def export_filter(method: str, out: str | Path, params=None, bake: bool = False, opset: int = 18,
                  fp16: bool = False, dynamo: bool = False) -> Path:
    """Export one frame step of ``method`` (svgf, asvgf, relax) to ``out``; returns the path.

    ``params``: None (shipped defaults), a params YAML or a Params object. ``bake``: knobs become constants.
    ``fp16``: frame buffers, history and output in float16 (compute stays float32 inside, as the torch step does;
    knobs float32, cameras float64). ``dynamo``: torch.export instead of TorchScript tracing (SVGF and A-SVGF: the
    same graph, ~10x slower to export).
    """
    import onnx

    if dynamo and method == "relax":
        # measured: the torch.export graph of ReLAX differs from the torch step by up to 4e2 (history) at 24x20
        # (0.9 at its own export size with unscaled radii); not investigated further, the trace is exact
        raise NotImplementedError("ReLAX exports through the TorchScript trace only (dynamo=False): torch.onnx's "
                                  "torch.export path gives a wrong graph for it")
    p = resolve_params(method, params)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    step = FilterStep(method, p, bake=bake).eval()
    dtype = torch.float16 if fp16 else torch.float32
    ex = example_inputs(step, 16, 12, dtype)
    with torch.no_grad():
        (_dynamo_export if dynamo else _trace_export)(step, ex, out, opset)
    _restore_inputs(out, step, ex)
    _basic_optimise(out)
    m = onnx.load(str(out))
    dname = "float16" if fp16 else "float32"
    knob_meta = {}
    for f in dataclasses.fields(p):
        if f.name in step.knobs:
            knob_meta[f.name] = {"default": float(getattr(p, f.name)), "range": list(f.metadata["range"]),
                                 "doc": f.metadata["doc"]}
    relax = method == "relax"
    meta = {
        "format": EXPORT_FORMAT,
        "format_version": str(EXPORT_VERSION),
        "kind": "filter",
        "method": method,
        "rtdenoise_version": rtdenoise.__version__,
        "scale": "1",
        "inputs": json.dumps(step.input_names()),
        "frame_inputs": json.dumps(step.frames + list(CAMERA_INPUTS) + step.extra),
        "optional_inputs": json.dumps(optional_inputs(method)),
        "params_as_inputs": "false" if bake else "true",
        "knobs": json.dumps(knob_meta),
        "settings": json.dumps({k: v for k, v in p.to_dict().items() if k not in step.knobs}),
        "baked": "settings always (level counts, switches, history caps: one graph per value)"
                 + ("; knobs too (--bake-params)" if bake else ""),
        "state": json.dumps({f"prev_{s}": f"next_{s}" for s in step.state} | {"prev_valid": "next_valid"}),
        "state_layout": json.dumps(state_layout(method, dname, p.supersample_factors)),
        "normalisation": ("linear HDR radiance in and out; diffuse and specular demodulated by NRD's factors "
                          "lerp(0.02, 1, (1 - specular_albedo) albedo) and lerp(0.02, 1, specular_albedo "
                          "lerp(0.1, 1, roughness)) inside" if relax else
                          "linear HDR radiance in and out; demodulated by max(albedo + specular_albedo, 1e-3) inside"),
        "exposure": "none: feed scene-referred radiance (sanitised: NaN -> 0, clamped to [0, max_radiance])",
        "size_multiple": "1",
        "output_size": "input size (the filters do not upscale; see docs/ENGINE.md)",
        "dtype": dname,
        "exporter": "torch.export (dynamo)" if dynamo else "TorchScript trace",
    }
    if relax:
        meta["frame_index"] = FRAME_INDEX_DOC
    if method == "asvgf":
        meta["exported_as"] = (
            "adaptive_levels=true: per-pixel level counts in the dense masked form (every a-trous level computed "
            "for all pixels; a pixel keeps level i's result where its count > i and is no tap of level i otherwise; "
            "equal to the torch step's compacted levels)" if p.adaptive_levels else
            "adaptive_levels=false: every surface pixel gets `levels` a-trous levels")
    del m.metadata_props[:]
    for k, v in meta.items():
        m.metadata_props.add(key=k, value=v)
    onnx.checker.check_model(m, full_check=True)
    onnx.save(m, str(out))
    return out
