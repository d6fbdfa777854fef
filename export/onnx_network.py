"""ONNX export of the recurrent network: one frame step with all recurrent state as explicit inputs/outputs.

Graph inputs (B = batch, h x w = input size, Ho x Wo = output size; both dynamic):
  color, albedo, emission   (B, 3, h, w) float  linear HDR radiance / albedo of this frame
  depth                     (B, 1, h, w)        view-space z (0 = background)
  motion                    (B, 2, h, w)        input pixels, previous minus current projection (format v1)
  normal / specular_albedo / roughness          as the model config lists them
  jitter                    (B, 2)              this frame's sub-pixel offset, input pixels (x right, y down)
  prev_illum                (B, 3, Ho, Wo)      state: previous output's log illumination (zeros on a reset)
  prev_hidden               (B, K, Ho, Wo)      state: recurrent features (zeros on a reset)
  prev_valid                (B, 1, 1, 1)        state: 1 when prev_* hold the previous frame, 0 on frame 0 / a cut
Graph outputs: output (B, 3, Ho, Wo) linear HDR, and illum, hidden, valid: the state to feed the next frame.
The output size is taken from the state's spatial size, so one file runs at any resolution.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import torch
from torch import Tensor, nn

import rtdenoise
from rtdenoise.atomic import staged_file
from rtdenoise.frame import Frame
from rtdenoise.models.infer import model_channels
from rtdenoise.models.network import RecurrentDenoiser, RecurrentState, dummy_frame, output_size_for

EXPORT_FORMAT = "rtdenoise-onnx"
EXPORT_VERSION = 1
STATE_INPUTS = ("prev_illum", "prev_hidden", "prev_valid")
STATE_OUTPUTS = ("illum", "hidden", "valid")


def network_input_names(model: RecurrentDenoiser) -> list[str]:
    return model_channels(model.cfg) + ["jitter"] + list(STATE_INPUTS)


class NetworkStep(nn.Module):
    """The network as a flat-tensor function (what the ONNX graph is)."""

    def __init__(self, model: RecurrentDenoiser):
        super().__init__()
        self.model = model
        self.channels = model_channels(model.cfg)

    def forward(self, *args: Tensor):
        n = len(self.channels)
        frame = Frame(**dict(zip(self.channels, args[:n])), jitter=args[n])
        state = RecurrentState(*args[n + 1: n + 4])
        out, new = self.model(frame, state, (state.illum.shape[-1], state.illum.shape[-2]))
        return out, new.illum, new.hidden, new.valid


def example_inputs(model: RecurrentDenoiser, w: int, h: int, dtype=torch.float32) -> tuple[Tensor, ...]:
    f = dummy_frame(model.cfg, w, h)
    st = RecurrentState.reset(1, model.n_hidden, output_size_for((w, h), model.cfg.scale), f.color)
    t = [getattr(f, c) for c in model_channels(model.cfg)] + [f.jitter, st.illum, st.hidden, st.valid]
    return tuple(x.to(dtype) for x in t)


def config_hash(model: RecurrentDenoiser, train_config: dict | None) -> str:
    blob = json.dumps({"model": model.cfg.model_dump(mode="json"), "train": train_config}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def export_network(model: RecurrentDenoiser, path: str | Path, opset: int = 18, fp16: bool = False,
                   train_config: dict | None = None) -> Path:
    """Export ``model`` to ``path``; returns the path. Metadata describes inputs, state and conventions."""
    with staged_file(path) as tmp:  # a killed export leaves no half-written graph under the final name
        _export_network(model=model, path=tmp, opset=opset, fp16=fp16, train_config=train_config)
    return Path(path)


def _export_network(model: RecurrentDenoiser, path: str | Path, opset: int = 18, fp16: bool = False,
                    train_config: dict | None = None) -> Path:
    import onnx

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    model = model.eval()
    dtype = torch.float16 if fp16 else torch.float32
    step = NetworkStep(model.to(dtype))
    names = network_input_names(model)
    img = {2: torch.export.Dim("h", min=2, max=8192), 3: torch.export.Dim("w", min=2, max=8192)}
    out = {2: torch.export.Dim("ho", min=2, max=16384), 3: torch.export.Dim("wo", min=2, max=16384)}
    n = len(step.channels)
    dyn = tuple([img] * n + [None, out, out, None])
    torch.onnx.export(step, example_inputs(model, 16, 12, dtype), str(path), dynamo=True, opset_version=opset,
                      dynamic_shapes=(dyn,), input_names=names, output_names=["output", *STATE_OUTPUTS],
                      external_data=False)
    m = onnx.load(str(path))
    meta = {
        "format": EXPORT_FORMAT,
        "format_version": str(EXPORT_VERSION),
        "kind": "network",
        "rtdenoise_version": rtdenoise.__version__,
        "scale": f"{model.cfg.scale:g}",
        "inputs": json.dumps(names),
        "frame_inputs": json.dumps(step.channels),
        "state": json.dumps(dict(zip(STATE_INPUTS, STATE_OUTPUTS))),
        "hidden_channels": str(model.n_hidden),
        "normalisation": "linear HDR radiance in and out; colour is demodulated by albedo and log(1+x)-encoded inside",
        "exposure": "none: feed scene-referred radiance; the network is trained with 2^U(-1,1) exposure augmentation",
        "size_multiple": "1 (the graph pads internally to a multiple of 4 at output size and crops)",
        "dtype": "float16" if fp16 else "float32",
        "model_config": json.dumps(model.cfg.model_dump(mode="json")),
        "config_hash": config_hash(model, train_config),
    }
    del m.metadata_props[:]
    for k, v in meta.items():
        m.metadata_props.add(key=k, value=v)
    onnx.checker.check_model(m, full_check=True)
    onnx.save(m, str(path))
    model.float()
    return path
