"""Shared fixtures: the bundled conformance sequences (an independent renderer's format-v1 output) and copies."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"
CONFORMANCE = DATA / "conformance"


@pytest.fixture(scope="session")
def conformance_dir() -> Path:
    return CONFORMANCE


@pytest.fixture
def room_copy(tmp_path: Path) -> Path:
    """A writable copy of conformance/room_x1 to break on purpose."""
    dst = tmp_path / "room_x1"
    shutil.copytree(CONFORMANCE / "room_x1", dst)
    return dst


@pytest.fixture(scope="session")
def render_sequence(tmp_path_factory):
    """Factory: render a small real sequence with the project's Mitsuba renderer, once per session per argument set.

    ``render_sequence("smoke", frames=8, output_size=(32, 32), scale=2)`` -> the sequence folder.
    """
    cache: dict = {}
    root = tmp_path_factory.mktemp("renders")

    def make(family: str = "smoke", **kw) -> Path:
        key = (family, tuple(sorted((k, str(v)) for k, v in kw.items())))
        if key not in cache:
            from rtdenoise.data_gen.config import SequenceConfig
            from rtdenoise.data_gen.mitsuba_env import init_mitsuba
            from rtdenoise.data_gen.render import render_jobs

            init_mitsuba()
            name = f"{family}_{len(cache)}"
            opts = {"seed": 1, "frames": 4, "output_size": (32, 32), "reference_spp": 16, "max_depth": 4, **kw}
            render_jobs([SequenceConfig(name=name, family=family, **opts).job()], root, progress=False)
            cache[key] = root / name
        return cache[key]

    return make


@pytest.fixture(scope="session")
def light_switch(render_sequence):
    """A real 48x48 light-switch render with gradient samples: static camera; at frame 2 the ceiling light goes off
    and a side lamp on (6 frames, 32-spp references)."""
    from rtdenoise.sequence import Sequence

    return Sequence(render_sequence("light_switch", frames=6, output_size=(48, 48), reference_spp=32, spp=1,
                                    gradient_samples=True, params={"switch_at": 2, "shake": 0.0}))


@pytest.fixture(scope="module")
def one_thread():
    """Tiny tensors on a shared 2-core machine: torch's intra-op threads spin-wait each other (measured 30x slower
    at 64x64 under load with 2 threads), so the tests that use this run single-threaded and restore it after."""
    import torch

    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def room():
    """Every frame of the bundled conformance room_x1 (all channels): the real input of the denoiser unit tests."""
    from rtdenoise.sequence import Sequence

    seq = Sequence(Path(__file__).parent / "data" / "conformance" / "room_x1")
    return [seq.frame(i) for i in range(len(seq))]
