"""The shipped networks at a camera cut and on a black frame, in torch and in their committed ONNX graphs.

A camera cut (motion vectors 1e6 px off screen on frames 1-2 of the conformance room) must give exactly what the
same frame gives with no history (frame 0's behaviour); an all-black colour sequence must come out black.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch

from rtdenoise.models.infer import load_model, model_channels, optional_channels
from rtdenoise.sequence import Sequence

CKPT = Path(__file__).resolve().parents[1] / "models" / "checkpoints"
CONFORMANCE = Path(__file__).parent / "data" / "conformance"
# (checkpoint, committed ONNX graph, conformance sequence)
SHIPPED = [("affinity", "affinity_x1", "room_x1"), ("affinity", "affinity_x2", "room_x2"),
           ("unet_x1", "unet_x1", "room_x1"), ("unet_x2", "unet_x2", "room_x2")]

pytestmark = pytest.mark.usefixtures("one_thread")


def frames_of(model, seq_name: str):
    seq = Sequence(CONFORMANCE / seq_name)
    names = [c for c in model_channels(model.cfg) + optional_channels(model.cfg) if seq.has(c)]
    return [seq.frame(i, channels=names) for i in range(len(seq))], seq.meta.output_size


def camera_cut(frames):
    """Frames 1 and 2 with every motion vector 1e6 px off screen."""
    return [dataclasses.replace(f, motion=torch.full_like(f.motion, 1e6)) if i in (1, 2) else f
            for i, f in enumerate(frames)]


def blacked(frames):
    return [dataclasses.replace(f, color=torch.zeros_like(f.color), emission=torch.zeros_like(f.emission),
                                reshade=None if f.reshade is None else torch.zeros_like(f.reshade)) for f in frames]


def torch_outputs(model, frames, size):
    outs, state = [], None
    with torch.no_grad():
        for f in frames:
            y, state = model(f, state, size)
            outs.append(y)
    return outs


def onnx_outputs(path, frames, size):
    from rtdenoise.export.runtime import OnnxStep

    rt = OnnxStep(path)
    outs = []
    for f in frames:
        arrays = {n: getattr(f, n).numpy() for n in rt.frame_inputs if getattr(f, n, None) is not None}
        outs.append(torch.from_numpy(np.asarray(rt.step(arrays, f.jitter.numpy(), size), np.float32)))
    return outs


@pytest.mark.parametrize("name, graph, seq_name", SHIPPED)
def test_camera_cut_gives_the_first_frame_output_in_torch(name, graph, seq_name):
    model = load_model(CKPT / f"{name}.pt")
    frames, size = frames_of(model, seq_name)
    cut = camera_cut(frames)
    outs = torch_outputs(model, cut, size)
    for i in (1, 2):
        alone = torch_outputs(model, cut[i:i + 1], size)[0]
        err = float((outs[i] - alone).abs().max())
        assert err < 1e-5, f"{name} frame {i}: {err} from the no-history output (mean {float(outs[i].mean()):.3f} " \
                           f"vs {float(alone.mean()):.3f})"


@pytest.mark.parametrize("name, graph, seq_name", SHIPPED)
def test_camera_cut_gives_the_first_frame_output_in_onnx(name, graph, seq_name):
    model = load_model(CKPT / f"{name}.pt")
    frames, size = frames_of(model, seq_name)
    cut = camera_cut(frames)
    outs = onnx_outputs(CKPT / f"{graph}.onnx", cut, size)
    for i in (1, 2):
        alone = onnx_outputs(CKPT / f"{graph}.onnx", cut[i:i + 1], size)[0]
        err = float((outs[i] - alone).abs().max())
        assert err < 1e-4 * max(1.0, float(alone.abs().max())), f"{graph} frame {i}: {err}"


@pytest.mark.parametrize("name, graph, seq_name", SHIPPED)
def test_black_frames_give_black_output_in_torch_and_onnx(name, graph, seq_name):
    model = load_model(CKPT / f"{name}.pt")
    frames, size = frames_of(model, seq_name)
    black = blacked(frames)
    for where, outs in (("torch", torch_outputs(model, black, size)),
                        ("onnx", onnx_outputs(CKPT / f"{graph}.onnx", black, size))):
        peak = max(float(o.abs().max()) for o in outs)
        assert peak <= 1e-3, f"{graph} ({where}): black in, {peak} out"
