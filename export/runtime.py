"""onnxruntime inference of exported rtdenoise models, carrying the recurrent state between frames.

No torch import here: an engine-side Python loop needs only numpy and onnxruntime (tested in a subprocess that
blocks torch).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import onnxruntime as ort


def providers() -> list[str]:
    have = ort.get_available_providers()
    return [p for p in ("CUDAExecutionProvider", "CPUExecutionProvider") if p in have]


_NP = {"tensor(float)": np.float32, "tensor(float16)": np.float16, "tensor(double)": np.float64,
       "tensor(int64)": np.int64}


class OnnxStep:
    """One exported frame step: ``step(frame_arrays, jitter, out_size)`` -> output (B, 3, Ho, Wo), carrying state.

    Networks (metadata ``kind: network``) output at ``out_size``; the affinity network (``kind: affinity``) at its
    graph's scale x the input size, with a filter's state layout. Classical filters (``kind: filter``) output at
    the input size; their ``frame_arrays`` also hold ``camera_to_world`` (B, 4, 4) and ``fov_x`` (B,) (ReLAX also
    ``frame_index`` (B,) int64; without it the number of steps taken so far is fed), missing optional buffers
    (metadata ``optional_inputs``: emission, motion, ...) are fed as zeros, and :meth:`set_params` changes the
    knobs between frames when they were exported as inputs.
    """

    def __init__(self, path: str | Path, threads: int = 0):
        self.path = Path(path)
        opts = ort.SessionOptions()
        if threads:
            opts.intra_op_num_threads = threads
        self.session = ort.InferenceSession(str(self.path), opts, providers=providers())
        self.meta = dict(self.session.get_modelmeta().custom_metadata_map)
        if self.meta.get("format") != "rtdenoise-onnx":
            raise ValueError(f"{self.path}: not an rtdenoise ONNX export (metadata format={self.meta.get('format')!r})")
        self.inputs = json.loads(self.meta["inputs"])
        self.frame_inputs = json.loads(self.meta["frame_inputs"])
        self.state_map = json.loads(self.meta["state"])  # input name -> output name
        self.scale = float(self.meta["scale"])
        self.dtype = np.float16 if self.meta.get("dtype") == "float16" else np.float32
        self.hidden = int(self.meta.get("hidden_channels", "0"))
        self.kind = self.meta.get("kind", "network")
        self.input_dtypes = {i.name: _NP[i.type] for i in self.session.get_inputs()}
        self.input_channels = {i.name: i.shape[1] for i in self.session.get_inputs() if len(i.shape) == 4}
        self.steps = 0  # frames stepped (ReLAX's frame_index when the caller gives none)
        self.output_names = [o.name for o in self.session.get_outputs()]
        self.state: dict[str, np.ndarray] | None = None
        # classical filters: knobs fed as inputs (when exported as inputs), zero-filled optional buffers
        self.knobs = json.loads(self.meta.get("knobs", "{}"))
        self.params = {k: v["default"] for k, v in self.knobs.items()} if self.meta.get("params_as_inputs") == "true" else {}
        self.optional = set(json.loads(self.meta.get("optional_inputs", "[]")))
        self.layout = json.loads(self.meta.get("state_layout", "{}"))

    def reset(self, batch: int, out_size: tuple[int, int]) -> None:
        """Start a new history (first frame, camera cut): zero state with valid = 0."""
        w, h = out_size
        self.state = {"prev_illum": np.zeros((batch, 3, h, w), self.dtype),
                      "prev_hidden": np.zeros((batch, self.hidden, h, w), self.dtype),
                      "prev_valid": np.zeros((batch, 1, 1, 1), self.dtype)}

    def set_params(self, **values: float) -> None:
        """Change knobs of a filter exported with params as inputs (e.g. sigma_l=20); range-checked."""
        for k, v in values.items():
            if k not in self.params:
                raise KeyError(f"{self.path}: {k!r} is not a knob input (have: {sorted(self.params)})")
            lo, hi = self.knobs[k]["range"]
            if not lo <= float(v) <= hi:
                raise ValueError(f"{k} = {v} is outside its range [{lo}, {hi}]")
            self.params[k] = float(v)

    def reset_filter(self, batch: int, in_size: tuple[int, int]) -> None:
        """Zero history of a filter (metadata ``state_layout``) with prev_valid = 0."""
        w, h = in_size
        s = int(self.scale)  # the graph's output (and output-size factors) is scale x the input size
        dims = {"B": batch, "H": h, "W": w, "Ho": h * s, "Wo": w * s}
        self.state = {n: np.zeros([dims.get(d, d) for d in spec["shape"]], self.input_dtypes[n])
                      for n, spec in self.layout.items()}

    def step(self, frame: dict[str, np.ndarray], jitter: np.ndarray, out_size: tuple[int, int]) -> np.ndarray:
        if self.kind in ("filter", "affinity"):  # the affinity network's state is declared as a filter's
            return self._step_filter(frame, jitter)
        if self.state is None or self.state["prev_illum"].shape[-2:] != (out_size[1], out_size[0]):
            self.reset(jitter.shape[0], out_size)
        with np.errstate(over="ignore"):  # 1e6 in a float16 graph becomes inf; the graph sanitises it
            feed = {n: np.ascontiguousarray(frame[n], dtype=self.dtype) for n in self.frame_inputs}
        feed["jitter"] = np.ascontiguousarray(jitter, dtype=self.dtype)
        feed.update(self.state)
        outs = dict(zip(self.output_names, self.session.run(None, feed)))
        self.state = {i: outs[o] for i, o in self.state_map.items()}
        return outs["output"]

    def _step_filter(self, frame: dict[str, np.ndarray], jitter: np.ndarray) -> np.ndarray:
        b, _, h, w = frame["color"].shape
        if self.state is None or self.state["prev_hit"].shape[-2:] != (h, w):
            self.reset_filter(b, (w, h))
        feed = {}
        with np.errstate(over="ignore"):  # 1e6 in a float16 graph becomes inf; the graph sanitises it
            for n in self.frame_inputs:
                x = frame.get(n)
                if x is None and n == "frame_index":
                    x = np.full((b,), self.steps)
                elif x is None:
                    if n not in self.optional:
                        raise KeyError(f"{self.path}: input {n!r} is required (optional: {sorted(self.optional)})")
                    x = np.zeros((b, self.input_channels[n], h, w))
                feed[n] = np.ascontiguousarray(x, dtype=self.input_dtypes[n])
            feed["jitter"] = np.ascontiguousarray(jitter, dtype=self.input_dtypes["jitter"])
        feed.update({k: np.asarray(v, np.float32) for k, v in self.params.items()})
        feed.update(self.state)
        outs = dict(zip(self.output_names, self.session.run(None, feed)))
        self.state = {i: outs[o] for i, o in self.state_map.items()}
        self.steps += 1
        return outs["output"]
