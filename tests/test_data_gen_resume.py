"""Scale-out: a SIGKILLed render leaves no truncated frame, and a rerun finishes the identical sequence; shards
of one output folder add up to the unsharded render."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from rtdenoise.exr import exr_info, read_exr
from rtdenoise.channels import CHANNELS

CONFIG = """
defaults: {family: smoke, frames: 6, output_size: [48, 48], spp: 2, reference_spp: 32, max_depth: 4}
sequences:
  - {name: a_x1, scale: 1}
  - {name: b_x2, scale: 2, reshade: true}
"""


def render(cfg: Path, out: Path, *extra: str, wait: bool = True):
    cmd = [sys.executable, "-m", "rtdenoise.app.cli", "render", str(cfg), "--out", str(out), "--no-progress", *extra]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if wait:
        output, _ = p.communicate(timeout=300)
        assert p.returncode == 0, output
    return p


def folder_contents(root: Path) -> dict[str, object]:
    """Every file of every sequence: EXR channels as arrays, sequence.json as parsed JSON."""
    out = {}
    for p in sorted(root.rglob("*")):
        if p.is_file():
            rel = str(p.relative_to(root))
            if p.suffix == ".exr":
                _, present = exr_info(p)
                names = [c for c, s in CHANNELS.items() if all(e in present for e in s.exr_names)]
                out[rel] = read_exr(p, names)
            else:
                out[rel] = json.loads(p.read_text()) if p.name == "sequence.json" else p.read_bytes()
    return out


def assert_same(a: dict, b: dict):
    assert sorted(a) == sorted(b)
    for k in a:
        if isinstance(a[k], dict) and k.endswith(".exr"):
            assert sorted(a[k]) == sorted(b[k]), k
            for c in a[k]:
                assert np.array_equal(a[k][c], b[k][c]), f"{k}:{c} differs"
        else:
            assert a[k] == b[k], k


@pytest.fixture(scope="module")
def clean_render(tmp_path_factory):
    root = tmp_path_factory.mktemp("resume")
    cfg = root / "cfg.yaml"
    cfg.write_text(CONFIG)
    render(cfg, root / "clean")
    return cfg, root, folder_contents(root / "clean")


@pytest.mark.slow
def test_sigkill_then_rerun_gives_the_identical_sequence_and_no_temp_files(clean_render):
    cfg, root, clean = clean_render
    out = root / "killed"
    p = render(cfg, out, wait=False)
    deadline = time.time() + 120
    while not (out / "a_x1" / "input" / "0001.exr").exists() and time.time() < deadline:
        time.sleep(0.02)
    time.sleep(0.15)  # land inside a later frame's work or write
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert p.returncode == -signal.SIGKILL
    finished = sorted((out).rglob("[0-9][0-9][0-9][0-9].exr"))
    assert finished, "the run was killed before writing any frame"
    assert not (out / "b_x2" / "sequence.json").exists()  # killed before the end: no metadata claims the frames
    for f in finished:  # every file under a final name is whole
        size, present = exr_info(f)
        assert size in ((48, 48), (24, 24)) and "color.R" in present
    render(cfg, out)
    assert list(out.rglob("*.tmp*")) == []
    assert_same(folder_contents(out), clean)


@pytest.mark.slow
def test_two_shards_add_up_to_the_unsharded_render(clean_render):
    cfg, root, clean = clean_render
    out = root / "sharded"
    render(cfg, out, "--shard", "1/2")
    assert not (out / "a_x1" / "sequence.json").exists()  # half the frames: not complete yet
    render(cfg, out, "--shard", "0/2")
    assert_same(folder_contents(out), clean)
