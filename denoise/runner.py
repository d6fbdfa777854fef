"""The stateful runner: a thin ``nn.Module`` that holds a method's knobs as ``nn.Parameter``s and runs a sequence.

It is the only object here that keeps anything between frames, and only when asked to (``forward`` returns the
state; :meth:`Denoiser.run_sequence` streams a whole folder). Gradients from a loss on any output frame reach
every knob through all earlier frames (BPTT), unless ``detach_every`` truncates it.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Iterable, Iterator

import torch
from torch import Tensor, nn

from rtdenoise.frame import Frame
from rtdenoise.sequence import Sequence

from . import method as method_module


class Denoiser(nn.Module):
    """Run ``method`` with ``params`` (defaults when None).

    >>> d = Denoiser("svgf")                                   # doctest: +SKIP
    >>> outputs, state = d([frame0, frame1, frame2])           # each output (B, 3, H_out, W_out)
    """

    def __init__(self, method: str, params=None, compile: bool = False):
        super().__init__()
        self.method = method
        self.impl = method_module(method)
        self.compile = compile  # run_sequence: the step torch.compile'd (compile_s: its compilation, seconds)
        self.compile_s = None
        p = params if params is not None else self.impl.Params()
        self.knobs = nn.ParameterDict({k: nn.Parameter(torch.as_tensor(getattr(p, k)).detach().clone().float())
                                       for k in p.knob_names()})
        self.settings = {k: getattr(p, k) for k in p.setting_names()}

    def params(self):
        """The params object the pure ``step`` takes, its knobs being this module's parameters (graph kept)."""
        return self.impl.Params(**dict(self.knobs.items()), **self.settings)

    def step(self, frame: Frame, state=None):
        return self.impl.step(frame, state, self.params())

    def forward(self, frames: Iterable[Frame], state=None, detach_every: int | None = None
                ) -> tuple[list[Tensor], object]:
        """Denoise frames in order; returns (outputs, final state). ``detach_every`` truncates BPTT."""
        outputs = []
        params = self.params()
        for i, f in enumerate(frames):
            if detach_every and i and i % detach_every == 0 and state is not None:
                state = detach_state(state)
            out, state = self.impl.step(f, state, params)
            outputs.append(out)
        return outputs, state

    def channels(self, seq: Sequence, full_pipeline: bool = False) -> list[str]:
        """The channels this method reads of ``seq``: what its ``contents`` need (specular, emission...), or every
        channel any scene could need with ``full_pipeline`` (what modelling only the scene's needs saves)."""
        return self.impl.channels(None if full_pipeline else seq.meta.contents, seq.channels)

    @torch.no_grad()
    def run_sequence(self, seq: Sequence, dtype: torch.dtype = torch.float32, full_pipeline: bool = False
                     ) -> Iterator[tuple[int, Tensor, float]]:
        """Yield (index, output, milliseconds) per frame; only the channels the method needs are read."""
        names = self.channels(seq, full_pipeline)
        params = self.params()

        def frame(i: int) -> Frame:
            f = seq.frame(i, channels=names, dtype=dtype, finite_gbuffers=False)
            f.extras.update(seq.frame_extras())
            return f

        step = self.impl.step
        if self.compile:
            step = compiled_step(self.impl.step)
            # compiled once for the first frame (no state) and once for a frame with state; those two frames are
            # run once untimed first (a step is a pure function: the outputs below are the same), so the
            # per-frame times hold no compilation and compile_s says what it cost
            t = time.perf_counter()
            state = None
            for i in range(min(2, len(seq))):
                _, state = step(frame(i), state, params)
            self.compile_s = time.perf_counter() - t
        state = None
        for i in range(len(seq)):
            f = frame(i)
            t = time.perf_counter()
            out, state = step(f, state, params)
            yield i, out, (time.perf_counter() - t) * 1e3


def compiled_step(step):
    """``torch.compile(step)`` for CPU frames of a fixed size (``dynamic=False``: a new size compiles again).
    Inductor keeps what it compiled on disk (TORCHINDUCTOR_CACHE_DIR, default /tmp/torchinductor_$USER), so a later
    process compiles the same step faster (docs/ENGINE.md, "Classical filters on CPU")."""
    return torch.compile(step, dynamic=False)


def detach_state(state):
    """Copy of a state dataclass with every tensor (recursively) detached."""
    import dataclasses

    if isinstance(state, Tensor):
        return state.detach()
    if dataclasses.is_dataclass(state):
        return dataclasses.replace(state, **{f.name: detach_state(getattr(state, f.name))
                                             for f in dataclasses.fields(state)})
    return state


def load_params(method: str, path: str | Path | None):
    impl = method_module(method)
    return impl.Params() if path is None else impl.Params.load_yaml(path)
