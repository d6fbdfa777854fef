"""What a method carries between frames, declared on its State dataclass, so one adapter can flatten any state.

Every carried tensor is a field declared with :func:`carried`: its shape with symbols (B batch; H, W the input
size; Ho, Wo the output size), its dtype ("frame": the frame's storage dtype, or "float64") and its meaning. A
nested dataclass (:class:`~rtdenoise.denoise.common.reproject.PrevGeometry`) declares its own fields the same
way and is flattened in place; :func:`diagnostic` fields are what a step reports for tests and tools, never fed
back. :func:`layout`, :func:`flatten` and :func:`unflatten` are all the ONNX adapter needs
(``prev_<name>`` in, ``next_<name>`` out).

The branch-free form of a step (``step(..., branch_free=True)``, what tracing can take) always receives a state:
its ``valid`` field (B, 1, 1, 1) says whether that state holds the previous frame. Every pass then runs, and
:func:`select_history` picks the temporal or the first-frame value with ``where`` (not a blend: 0 * NaN is NaN).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import torch
from torch import Tensor


@dataclass(frozen=True)
class Slot:
    """One carried tensor: shape (ints and the symbols B, H, W, Ho, Wo), dtype ("frame" or "float64"), meaning."""

    shape: tuple
    meaning: str
    dtype: str = "frame"
    only_if: str | None = None  # a params setting that must be true for the tensor to exist (e.g. supersample_factors)
    at_output: str | None = None  # a params setting: when true and the output is larger, the tensor is at Ho x Wo

    def sized(self, params, upscaled: bool) -> "Slot":
        if not (self.at_output and upscaled and bool(getattr(params, self.at_output))):
            return self
        return dataclasses.replace(self, shape=tuple({"H": "Ho", "W": "Wo"}.get(s, s) for s in self.shape))


def carried(shape: tuple, meaning: str, dtype: str = "frame", only_if: str | None = None,
            at_output: str | None = None, default=dataclasses.MISSING):
    """A State field that is carried to the next frame (declared for :func:`layout`)."""
    return dataclasses.field(default=default, metadata={"slot": Slot(tuple(shape), meaning, dtype, only_if,
                                                                     at_output)})


def nested(of: type, default=dataclasses.MISSING):
    """A State field holding a dataclass ``of`` whose own carried fields are flattened in place."""
    return dataclasses.field(default=default, metadata={"nested": of})


def parts(slots: dict[str, tuple[str, Slot]], build: Callable[[dict[str, Tensor]], object], default=None):
    """A field holding an object of another module (the camera): flat name -> (its attribute, slot); ``build``
    makes the object back from {attribute: tensor}."""
    return dataclasses.field(default=default, metadata={"parts": slots, "build": build})


def diagnostic(meaning: str):
    """A State field a step reports (tests, tools, the bench) but never reads back."""
    return dataclasses.field(default=None, metadata={"diagnostic": meaning})


def validity():
    """The ``valid`` field every temporal State ends with: None on the torch path (a state is the previous
    frame's); (B, 1, 1, 1) in the branch-free form, 0 where the state is a placeholder (first frame, camera cut)."""
    return carried(("B", 1, 1, 1), "1: this state holds the previous frame; 0: first frame or camera cut (the "
                                   "step ignores every other tensor of it)", default=None)


@dataclass(frozen=True)
class GraphInputs:
    """What a method's branch-free step reads when it runs as a graph (the ONNX export's per-method facts).

    ``frame``: the frame buffers (format-v1 names), always inputs; ``optional``: those an engine may feed as zeros
    (the result then equals the torch step without them); ``frame_index``: the step reads ``Frame.index``;
    ``normalisation``: how it demodulates (metadata); ``torch_export``: why the torch.export path is refused
    (None: allowed); ``describe(params)``: more metadata for a params object; ``extra(params)``: frame buffers
    a params object adds to ``frame`` (and to ``optional``: the second element)."""

    frame: tuple[str, ...]
    optional: tuple[str, ...]
    normalisation: str
    frame_index: bool = False
    torch_export: str | None = None
    describe: Callable[[object], dict[str, str]] | None = None
    extra: Callable[[object], tuple[tuple[str, ...], tuple[str, ...]]] | None = None

    def frame_for(self, params) -> tuple[str, ...]:
        """The frame buffers the graph of ``params`` reads."""
        return self.frame + (self.extra(params)[0] if self.extra is not None else ())

    def optional_for(self, params) -> tuple[str, ...]:
        """Those of :meth:`frame_for` an engine may feed as zeros."""
        return self.optional + (self.extra(params)[1] if self.extra is not None else ())


def _enabled(slot: Slot, params) -> bool:
    return slot.only_if is None or bool(getattr(params, slot.only_if))


def layout(cls, params, upscaled: bool = False) -> dict[str, Slot]:
    """Every carried tensor of State class ``cls`` under ``params``, by flat name, in field order."""
    out: dict[str, Slot] = {}
    for f in dataclasses.fields(cls):
        m = f.metadata
        if "slot" in m and _enabled(m["slot"], params):
            out[f.name] = m["slot"].sized(params, upscaled)
        elif m.get("nested"):
            out.update(layout(m["nested"], params, upscaled))
        elif "parts" in m:
            out.update({name: slot for name, (_, slot) in m["parts"].items()})
    return out


def flatten(state, params) -> dict[str, Tensor]:
    """The carried tensors of ``state`` by flat name (the keys of :func:`layout`)."""
    out: dict[str, Tensor] = {}
    for f in dataclasses.fields(state):
        m, v = f.metadata, getattr(state, f.name)
        if "slot" in m and _enabled(m["slot"], params):
            out[f.name] = v
        elif m.get("nested"):
            out.update(flatten(v, params))
        elif "parts" in m:
            out.update({name: getattr(v, attr) for name, (attr, _) in m["parts"].items()})
    return out


def unflatten(cls, tensors: dict[str, Tensor], params):
    """State class ``cls`` from flat tensors (as :func:`flatten` gives them); undeclared fields take defaults."""
    kw = {}
    for f in dataclasses.fields(cls):
        m = f.metadata
        if "slot" in m and _enabled(m["slot"], params):
            kw[f.name] = tensors[f.name]
        elif m.get("nested"):
            kw[f.name] = unflatten(m["nested"], tensors, params)
        elif "parts" in m:
            kw[f.name] = m["build"]({attr: tensors[name] for name, (attr, _) in m["parts"].items()})
    return cls(**kw)


def history_ok(state) -> Tensor | None:
    """``state.valid > 0.5`` (B, 1, 1, 1) bool for the branch-free form; None when the state has no flag."""
    valid = getattr(state, "valid", None)
    return None if valid is None else valid > 0.5


def select_history(ok: Tensor, temporal: Tensor, first: Tensor) -> Tensor:
    """``temporal`` where the history is valid (``ok`` (B, 1, 1, 1) bool), else the first frame's value."""
    return torch.where(ok.reshape(ok.shape[0], *([1] * (temporal.dim() - 1))), temporal, first)
