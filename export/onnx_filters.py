"""ONNX export of the classical filters: one frame step of any method with a branch-free form, history as explicit I/O.

A method's pure ``step(frame, state, params)`` takes dataclasses and ``state=None`` on the first frame; its
``branch_free=True`` form (what tracing can take) always takes a state whose ``valid`` (B, 1, 1, 1) says whether it
holds the previous frame, runs every pass with no host-side test, and selects the first-frame result with
``where`` where it does not, so ONE graph serves the first frame, camera cuts and later frames. This module is only
the adapter: the State dataclass declares its own tensor layout (:mod:`rtdenoise.denoise.common.state`), and
:class:`FilterStep` flattens any state into named tensors (``prev_<name>`` in, ``next_<name>`` out) around that
step; the method module's ``GRAPH_INPUTS`` says which frame buffers it reads. The camera inverse
(``torch.linalg.inv``, no ONNX op) is translated to a closed-form 4x4 cofactor inverse.

Params: knobs (continuous) are graph inputs by default, 0-dim float32 named as in the params dataclass, so an engine
slider changes them without re-export; ``bake=True`` makes them constants. Settings (level counts, switches, the
history cap) and the output scale are Python values and are always baked: a different one is a different graph.

Export path: TorchScript tracing (``torch.onnx.export(..., dynamo=False)``, ~10-25 s a graph here) by default;
``dynamo=True`` is the torch.export path (2-3 min a graph). A trace records Python values computed from tensors as
constants, so :func:`export_filter` fails on any TracerWarning outside a short list of tests whose traced result is
the same for every H, W >= 4 (``TRACE_OK``), and the parity tests run two resolutions from one file.

Output: ``scale`` 1 (default) outputs at input size; an integer ``scale`` > 1 outputs at (scale W, scale H), with the
method's remodulation there (``factors_at_output``: the supersampled factors accumulated at output size, as the
torch step does when the sequence's output is larger).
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
from rtdenoise.atomic import staged_file
from rtdenoise.channels import spec as channel_spec
from rtdenoise.denoise import METHODS, method as method_module
from rtdenoise.denoise.common.state import flatten, layout, unflatten
from rtdenoise.frame import Camera, Frame

from .onnx_network import EXPORT_FORMAT, EXPORT_VERSION

# TracerWarnings whose traced result is right for every input the graph accepts (H, W >= 4): a size test on image
# axes (gbuffer fwidth: axis length < 2), a channel-count test (reprojection: object id packed or not), ReLAX's
# "pre-pass off" test on its radius setting scaled by H / radius_reference_height (its sign is the setting's at
# every H), the supersampled factors' channel-count test (fixed per graph), and "output larger than input" (the
# output is the input times the graph's fixed scale)
TRACE_OK = ("if n < 2:", "if v.shape[1] > nh + 5:", "if radius <= 0:",
            "if previous is None or previous.shape[1] != factors.shape[1] + 1:",
            "return output_size is not None and tuple(output_size) != (x.shape[-1], x.shape[-2])")
CAMERA_INPUTS = ("camera_to_world", "fov_x")
# the SVGF graph's frame buffers (the report's live panel feeds them)
FRAME_INPUTS = method_module("svgf").GRAPH_INPUTS.frame


def exportable() -> list[str]:
    """The methods with a branch-free step and declared graph inputs."""
    return [m for m in METHODS if hasattr(method_module(m), "GRAPH_INPUTS")]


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


# --- the adapter: flat tensors <-> the method's State, around its branch-free step ------------------------

def check_exportable(method: str, params, scale: int = 1) -> None:
    if method not in exportable():
        raise NotImplementedError(f"ONNX export of {method!r} is not implemented (exportable: "
                                  f"{', '.join(exportable())})")
    if getattr(params, "use_object_id", False):
        raise ValueError("use_object_id is not exported (the graph has no object_id input)")
    if int(scale) != scale or scale < 1:
        raise ValueError(f"scale must be a whole number >= 1 (got {scale})")


def _dims(shape: tuple) -> dict[int, str]:
    """The dynamic axes of a layout shape: H, W -> h, w (input size), Ho, Wo -> ho, wo (output size)."""
    return {i: s.lower() for i, s in enumerate(shape) if s in ("H", "W", "Ho", "Wo")}


def image_axes(frames: list[str], state_layout: dict, scale: int) -> dict[str, dict[int, str]]:
    """The dynamic axes of a step graph: every frame buffer (h, w), the output (ho, wo when upscaling) and every
    state tensor with an image size, as ``prev_<name>`` and ``next_<name>``."""
    out = {n: {2: "h", 3: "w"} for n in frames if n != "jitter"}
    out["output"] = {2: "ho", 3: "wo"} if scale != 1 else {2: "h", 3: "w"}
    for s, slot in state_layout.items():
        if _dims(slot.shape):
            out[f"prev_{s}"] = out[f"next_{s}"] = _dims(slot.shape)
    return out


class FilterStep(nn.Module):
    """A classical filter as a flat-tensor function (what the ONNX graph is).

    forward(*frame inputs, jitter, camera_to_world, fov_x, [frame_index], [*knobs], *prev_state)
    -> (output, *next_state). The state is the method's State layout (``prev_valid`` among it); knobs are inputs
    unless ``bake``, then buffers (constants in the graph). ``scale``: output size = scale x input size.
    """

    def __init__(self, method: str, params, bake: bool = False, scale: int = 1):
        super().__init__()
        check_exportable(method, params, scale)
        self.method, self.bake, self.scale = method, bake, int(scale)
        self.impl = method_module(method)
        self.graph = self.impl.GRAPH_INPUTS
        self.frames = list(self.graph.frame_for(params))
        self.extra = ["frame_index"] if self.graph.frame_index else []
        self.knobs = list(params.knob_names())
        self.settings = {k: getattr(params, k) for k in params.setting_names()}
        self.layout = layout(self.impl.State, params, upscaled=self.scale != 1)
        self.state = list(self.layout)
        for k in self.knobs:
            self.register_buffer(f"knob_{k}", torch.as_tensor(getattr(params, k)).detach().float().clone())

    def input_names(self) -> list[str]:
        return (self.frames + ["jitter", *CAMERA_INPUTS] + self.extra + ([] if self.bake else self.knobs)
                + [f"prev_{s}" for s in self.state])

    def output_names(self) -> list[str]:
        return ["output", *[f"next_{s}" for s in self.state]]

    def dynamic_axes(self) -> dict[str, dict[int, str]]:
        """Every input and output with a dynamic image size, and its axes' names."""
        return image_axes(self.frames, self.layout, self.scale)

    def forward(self, *args: Tensor):
        it = iter(args)
        buffers = {n: next(it) for n in self.frames}
        jitter, to_world, fov = next(it), next(it), next(it)
        extra = {n: next(it) for n in self.extra}
        knobs = {k: getattr(self, f"knob_{k}") if self.bake else next(it) for k in self.knobs}
        prev = {s: next(it) for s in self.state}
        params = self.impl.Params(**knobs, **self.settings)
        cam = Camera(to_world, fov, torch.zeros_like(fov), torch.zeros_like(fov))
        # ReLAX's prepass hashes Frame.index * 0.61803 in float64: an int64 frame number cast to float64 is exact
        index = extra["frame_index"].to(torch.float64) if "frame_index" in extra else 0
        h, w = buffers["color"].shape[-2:]
        extras = {"output_size": (w * self.scale, h * self.scale)} if self.scale != 1 else {}
        frame = Frame(**buffers, jitter=jitter, camera=cam, index=index, extras=extras)
        out, new = self.impl.step(frame, unflatten(self.impl.State, prev, params), params, branch_free=True)
        flat = flatten(new, params)
        # + 0: an output that is an input unchanged (the camera) would make the exporter name the input after it
        return (out, *[flat[s] if _dims(self.layout[s].shape) else flat[s] + 0 for s in self.state])


def zeros_state(step: FilterStep, b: int, w: int, h: int, dtype=torch.float32) -> list[Tensor]:
    """The reset history (what an engine feeds with prev_valid = 0) for input size (w, h), in input order."""
    dims = {"B": b, "H": h, "W": w, "Ho": h * step.scale, "Wo": w * step.scale}
    dtypes = {"frame": dtype, "float32": torch.float32, "float64": torch.float64}
    return [torch.zeros([dims.get(d, d) for d in slot.shape], dtype=dtypes[slot.dtype])
            for slot in step.layout.values()]


def example_inputs(step: FilterStep, w: int, h: int, dtype=torch.float32) -> tuple[Tensor, ...]:
    """A plausible frame (a tilted plane) and a zero history of size (w, h), in the graph's input order."""
    g = torch.Generator().manual_seed(0)
    t = {n: torch.rand(1, len(channel_spec(n).components), h, w, generator=g) for n in step.frames}
    t["depth"] = t["depth"] + 1.0
    t["normal"] = torch.nn.functional.normalize(t["normal"] + 0.5, dim=1)
    t = {n: v.to(dtype) for n, v in t.items()}
    to_world = torch.eye(4, dtype=torch.float64)[None]
    fov = torch.tensor([50.0], dtype=torch.float64)
    extra = [torch.zeros(1, dtype=torch.int64) for _ in step.extra]
    knobs = [torch.as_tensor(getattr(step, f"knob_{k}")).clone() for k in ([] if step.bake else step.knobs)]
    return (*[t[n] for n in step.frames], torch.zeros(1, 2, dtype=dtype), to_world, fov, *extra, *knobs,
            *zeros_state(step, 1, w, h, dtype))


def state_layout(step: FilterStep, dtype: str) -> dict[str, dict]:
    """Per state input: shape with symbolic B/H/W (Ho/Wo: output size), dtype, meaning (metadata ``state_layout``)."""
    return {f"prev_{k}": {"shape": list(s.shape), "dtype": dtype if s.dtype == "frame" else s.dtype,
                          "meaning": s.meaning} for k, s in step.layout.items()}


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
    try:
        ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def _trace_export(step: FilterStep, ex: tuple[Tensor, ...], out: Path, opset: int) -> None:
    """torch.onnx.export through TorchScript tracing, H and W dynamic; fails on a TracerWarning not in TRACE_OK
    (a Python value taken from a tensor would be a constant of the example input in the graph). The symbolics for
    linalg_inv, deg2rad, frac and tan are registered process-wide (the TorchScript exporter has no per-call table)."""
    torch.onnx.register_custom_op_symbolic("aten::linalg_inv", _ts_inverse4, opset)
    torch.onnx.register_custom_op_symbolic("aten::deg2rad", _ts_deg2rad, opset)
    torch.onnx.register_custom_op_symbolic("aten::frac", _ts_frac, opset)
    torch.onnx.register_custom_op_symbolic("aten::tan", _ts_tan, opset)
    dyn = step.dynamic_axes()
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
    dims = {"h": hh, "w": ww, "ho": hh * step.scale, "wo": ww * step.scale}
    axes = step.dynamic_axes()
    dyn = tuple({i: dims[d] for i, d in axes[n].items()} if n in axes else None for n in step.input_names())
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
    axes = step.dynamic_axes()
    ins = []
    for n, a in zip(names, ex):
        if n in have:
            ins.append(have[n])
            continue
        shape = [axes.get(n, {}).get(i, d) for i, d in enumerate(a.shape)]
        elem = onnx.helper.np_dtype_to_tensor_dtype(a.numpy().dtype)
        ins.append(onnx.helper.make_tensor_value_info(n, elem, shape))
    del m.graph.input[:]
    m.graph.input.extend(ins)
    onnx.save(m, str(path))


def export_filter(method: str, out: str | Path, params=None, bake: bool = False, opset: int = 18,
                  fp16: bool = False, dynamo: bool = False, scale: int = 1) -> Path:
    """Export one frame step of ``method`` (any of :func:`exportable`) to ``out``; returns the path.

    ``params``: None (shipped defaults), a params YAML or a Params object. ``bake``: knobs become constants.
    ``fp16``: frame buffers, history and output in float16 (compute stays float32 inside, as the torch step does;
    knobs float32, cameras float64). ``dynamo``: torch.export instead of TorchScript tracing (the same graph,
    ~10x slower to export). ``scale``: the output is scale x the input size (a whole number; 1: input size).
    """
    with staged_file(out) as tmp:  # a killed export leaves no half-written graph under the final name
        _export_filter(method, tmp, params=params, bake=bake, opset=opset, fp16=fp16, dynamo=dynamo, scale=scale)
    return Path(out)


def _export_filter(method: str, out: str | Path, params=None, bake: bool = False, opset: int = 18,
                   fp16: bool = False, dynamo: bool = False, scale: int = 1) -> Path:
    import onnx

    impl = method_module(method)
    p = resolve_params(method, params)
    check_exportable(method, p, scale)
    if dynamo and impl.GRAPH_INPUTS.torch_export is not None:
        raise NotImplementedError(impl.GRAPH_INPUTS.torch_export)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    step = FilterStep(method, p, bake=bake, scale=scale).eval()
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
    at_output = step.scale != 1 and any(s.shape[-1] == "Wo" for s in step.layout.values())
    meta = {
        "format": EXPORT_FORMAT,
        "format_version": str(EXPORT_VERSION),
        "kind": "filter",
        "method": method,
        "rtdenoise_version": rtdenoise.__version__,
        "scale": str(step.scale),
        "inputs": json.dumps(step.input_names()),
        "frame_inputs": json.dumps(step.frames + list(CAMERA_INPUTS) + step.extra),
        "optional_inputs": json.dumps(list(impl.GRAPH_INPUTS.optional_for(p))),
        "params_as_inputs": "false" if bake else "true",
        "knobs": json.dumps(knob_meta),
        "settings": json.dumps({k: v for k, v in p.to_dict().items() if k not in step.knobs}),
        "baked": "settings and the output scale always (level counts, switches, history caps: one graph per value)"
                 + ("; knobs too (--bake-params)" if bake else ""),
        "state": json.dumps({f"prev_{s}": f"next_{s}" for s in step.state}),
        "state_layout": json.dumps(state_layout(step, dname)),
        "normalisation": impl.GRAPH_INPUTS.normalisation,
        "exposure": "none: feed scene-referred radiance (sanitised: NaN -> 0, clamped to [0, max_radiance])",
        "size_multiple": "1",
        "output_size": "input size" if step.scale == 1 else (
            f"{step.scale} x input size" + (", remodulated there with the supersampled factors accumulated at "
                                            "output size (factors_at_output)" if at_output else
                                            ", the jitter-aware bicubic of the input-size result")),
        "dtype": dname,
        "exporter": "torch.export (dynamo)" if dynamo else "TorchScript trace",
    }
    if impl.GRAPH_INPUTS.frame_index:
        meta["frame_index"] = ("this frame's number (B,) int64 (the torch step uses Frame.index, the frame's "
                               "position in its sequence)")
    if impl.GRAPH_INPUTS.describe is not None:
        meta.update(impl.GRAPH_INPUTS.describe(p))
    del m.metadata_props[:]
    for k, v in meta.items():
        m.metadata_props.add(key=k, value=v)
    onnx.checker.check_model(m, full_check=True)
    onnx.save(m, str(out))
    return out
