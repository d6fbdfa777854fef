"""ONNX export of the affinity filter network (models/affinity.py): one frame step, its history as explicit I/O.

The network's step is already branch-free (a state with ``valid`` 0 is "no history"), and its
:class:`~rtdenoise.models.affinity.AffinityState` declares its tensors as the filters' states do, so this module is
the filters' adapter again: the state is flattened generically (``prev_<name>`` in, ``next_<name>`` out, metadata
``state_layout``) and the graph is traced as the filters' are (:func:`rtdenoise.export.onnx_filters._trace_export`).

Graph inputs: the frame buffers of ``models.affinity.CHANNELS`` (B, C, h, w), ``jitter`` (B, 2), the state.
Output: (B, 3, scale h, scale w). One model serves every scale; a graph is exported for one whole-number scale
(the output size is the input's times it, remodulated there with the factors accumulated at output size).
"""

from __future__ import annotations

import json
from pathlib import Path

import torch
from torch import Tensor, nn

import rtdenoise
from rtdenoise.atomic import staged_file
from rtdenoise.denoise.common.state import flatten, layout, unflatten
from rtdenoise.frame import Frame
from rtdenoise.models.affinity import CHANNELS, GRADIENT_CHANNELS, AffinityDenoiser, AffinityState

from .onnx_filters import _basic_optimise, _dims, _restore_inputs, _trace_export, image_axes
from .onnx_network import EXPORT_FORMAT, EXPORT_VERSION, config_hash


class AffinityStep(nn.Module):
    """The affinity network as a flat-tensor function: (*frame buffers, jitter, *prev_state) -> (output,
    *next_state); ``scale``: output size = scale x input size."""

    def __init__(self, model: AffinityDenoiser, scale: int = 1):
        super().__init__()
        if int(scale) != scale or scale < 1:
            raise ValueError(f"scale must be a whole number >= 1 (got {scale})")
        self.model, self.scale = model, int(scale)
        self.frames = list(CHANNELS) + (list(GRADIENT_CHANNELS) if model.cfg.gradient_input else [])
        self.layout = layout(AffinityState, model.cfg, upscaled=self.scale != 1)
        self.state = list(self.layout)

    def input_names(self) -> list[str]:
        return self.frames + ["jitter"] + [f"prev_{s}" for s in self.state]

    def output_names(self) -> list[str]:
        return ["output", *[f"next_{s}" for s in self.state]]

    def dynamic_axes(self) -> dict[str, dict[int, str]]:
        return image_axes(self.frames, self.layout, self.scale)

    def forward(self, *args: Tensor):
        it = iter(args)
        buffers = {n: next(it) for n in self.frames}
        jitter = next(it)
        prev = {s: next(it) for s in self.state}
        h, w = buffers["color"].shape[-2:]
        frame = Frame(**buffers, jitter=jitter)
        out, new = self.model(frame, unflatten(AffinityState, prev, self.model.cfg), (w * self.scale, h * self.scale))
        flat = flatten(new, self.model.cfg)
        return (out, *[flat[s] if _dims(self.layout[s].shape) else flat[s] + 0 for s in self.state])


def example_inputs(step: AffinityStep, w: int, h: int, dtype=torch.float32) -> tuple[Tensor, ...]:
    """A plausible frame (random buffers on a plane at depth 1-2) and the reset history, in input order."""
    g = torch.Generator().manual_seed(0)
    sizes = {"color": 3, "albedo": 3, "specular_albedo": 3, "emission": 3, "normal": 3, "depth": 1, "motion": 2,
             "reshade": 3}
    t = {n: torch.rand(1, sizes[n], h, w, generator=g) for n in step.frames}
    t["depth"] = t["depth"] + 1.0
    t["normal"] = torch.nn.functional.normalize(t["normal"] + 0.5, dim=1)
    state = AffinityState.reset(step.model.cfg, 1, (w, h), (w * step.scale, h * step.scale), t["color"])
    flat = flatten(state, step.model.cfg)
    return (*[t[n].to(dtype) for n in step.frames], torch.zeros(1, 2, dtype=dtype),
            *[flat[s].to(torch.float32 if step.layout[s].dtype == "float32" else dtype) for s in step.state])


def export_affinity(model: AffinityDenoiser, path: str | Path, scale: int = 1, opset: int = 18, fp16: bool = False,
                    train_config: dict | None = None) -> Path:
    """Export ``model`` for output size = ``scale`` x input size to ``path``; returns the path."""
    with staged_file(path) as tmp:  # a killed export leaves no half-written graph under the final name
        _export_affinity(model=model, path=tmp, scale=scale, opset=opset, fp16=fp16, train_config=train_config)
    return Path(path)


def _export_affinity(model: AffinityDenoiser, path: str | Path, scale: int = 1, opset: int = 18, fp16: bool = False,
                     train_config: dict | None = None) -> Path:
    import onnx

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    dtype = torch.float16 if fp16 else torch.float32
    step = AffinityStep(model.eval().to(dtype), scale).eval()
    ex = example_inputs(step, 16, 12, dtype)
    with torch.no_grad():
        _trace_export(step, ex, path, opset)
    _restore_inputs(path, step, ex)
    _basic_optimise(path)
    model.float()
    m = onnx.load(str(path))
    dname = "float16" if fp16 else "float32"
    meta = {
        "format": EXPORT_FORMAT,
        "format_version": str(EXPORT_VERSION),
        "kind": "affinity",
        "rtdenoise_version": rtdenoise.__version__,
        "scale": str(step.scale),
        "inputs": json.dumps(step.input_names()),
        "frame_inputs": json.dumps(step.frames),
        "optional_inputs": json.dumps([]),
        "state": json.dumps({f"prev_{s}": f"next_{s}" for s in step.state}),
        "state_layout": json.dumps({f"prev_{k}": {"shape": list(s.shape), "dtype": dname if s.dtype == "frame"
                                                  else s.dtype, "meaning": s.meaning}
                                    for k, s in step.layout.items()}),
        "normalisation": "linear HDR radiance in and out; demodulated by albedo + specular albedo inside",
        "exposure": "none: feed scene-referred radiance (sanitised: NaN -> 0, clamped to max_radiance)",
        "size_multiple": "1",
        "output_size": "input size" if step.scale == 1 else f"{step.scale} x input size",
        "dtype": dname,
        "model_config": json.dumps(model.cfg.model_dump(mode="json")),
        "config_hash": config_hash(model, train_config),
        "exporter": "TorchScript trace",
    }
    del m.metadata_props[:]
    for k, v in meta.items():
        m.metadata_props.add(key=k, value=v)
    onnx.checker.check_model(m, full_check=True)
    onnx.save(m, str(path))
    return path
