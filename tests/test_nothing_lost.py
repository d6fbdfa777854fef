"""Nothing lost: every command that writes (render, denoise, train, tune, export, bench), killed with SIGKILL at a
seeded random point of its work and run again, ends with the result of an uninterrupted run, and what the kill
left under a final name is whole (a rename makes a file or folder appear only when complete).

The rerun is what a user types after a crash: render as before (it resumes), train and tune with --resume,
denoise, bench and export with --overwrite (their output appears only complete, so there is nothing to resume).
Inputs are the smallest real ones: the bundled conformance room (4 frames, 64x64), 16x16 renders, a few steps.
"""

from __future__ import annotations

import json
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from rtdenoise.channels import CHANNELS
from rtdenoise.exr import exr_info, read_exr

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow


def command(*args) -> list[str]:
    return [sys.executable, "-m", "rtdenoise.app.cli", *map(str, args)]


def run(*args, started=None) -> float:
    """Run a command to the end; returns the seconds from when ``started()`` first held (its work began; default:
    the start) to the end."""
    p = subprocess.Popen(command(*args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    t = time.perf_counter()
    while started is not None and not started() and p.poll() is None:
        time.sleep(0.01)
    t = time.perf_counter() if started is not None else t
    _, err = p.communicate(timeout=300)
    assert p.returncode == 0, err[-3000:]
    return time.perf_counter() - t


def kill_during(args, started, window_s: float, seed: int) -> bool:
    """Start a command, wait until ``started()`` says its work has begun, SIGKILL it a seeded random time within
    ``window_s`` later. Returns whether it was still running (killed mid-work)."""
    p = subprocess.Popen(command(*args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 180
    while not started() and p.poll() is None and time.time() < deadline:
        time.sleep(0.01)
    time.sleep(float(np.random.default_rng(seed).uniform(0.0, window_s)))
    p.send_signal(signal.SIGKILL)
    p.wait()
    return p.returncode == -signal.SIGKILL


def kill_before_done(args, started, final: Path, work_s: float, seed: int, attempts: int = 4,
                     reset: Path | None = None) -> None:
    """:func:`kill_during` within the first 0.8 ``work_s`` (the uninterrupted run's seconds from ``started`` to its
    end) until a kill lands before ``final`` appears: a loaded machine may finish sooner than the clean run did,
    and a kill after the rename tests nothing. Each try halves the window; a finished try's output (``reset``,
    default ``final``) is removed."""
    window = 0.8 * work_s
    reset = final if reset is None else reset
    for i in range(attempts):
        if kill_during(args, started, window, seed + 100 * i) and not final.exists():
            return
        if reset.is_dir():
            shutil.rmtree(reset)
        reset.unlink(missing_ok=True)
        window /= 2
    pytest.fail(f"{attempts} kills of {' '.join(map(str, args))} all came after {final.name} appeared")


def exr_contents(path: Path) -> dict:
    _, present = exr_info(path)
    return read_exr(path, [c for c, s in CHANNELS.items() if all(e in present for e in s.exr_names)])


def same_arrays(a: dict, b: dict) -> bool:
    return sorted(a) == sorted(b) and all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)


# ------------------------------------------------------------------------------------------------ render
RENDER = """
defaults: {family: smoke, frames: 2, output_size: [16, 16], spp: 1, reference_spp: 16, max_depth: 3}
sequences:
  - {name: a_x1, scale: 1}
  - {name: b_x2, scale: 2}
"""


def folder_files(root: Path) -> dict:
    out = {}
    for p in sorted(root.rglob("*")):
        if p.is_file():
            rel = str(p.relative_to(root))
            out[rel] = exr_contents(p) if p.suffix == ".exr" else json.loads(p.read_text())
    return out


def test_render_killed_and_rerun_equals_an_uninterrupted_render(tmp_path):
    cfg = tmp_path / "r.yaml"
    cfg.write_text(RENDER)
    clean = tmp_path / "clean"
    work_s = run("render", cfg, "--out", clean, "--no-progress",
                 started=lambda: (clean / "a_x1" / "input" / "0000.exr").exists())
    out = tmp_path / "killed"
    kill_before_done(["render", cfg, "--out", out, "--no-progress"],
                     lambda: (out / "a_x1" / "input" / "0000.exr").exists(), out / "b_x2" / "sequence.json", work_s,
                     seed=1, reset=out)
    for f in out.rglob("[0-9][0-9][0-9][0-9].exr"):  # whatever is under a final name is a whole frame
        assert exr_info(f)[0] in ((16, 16), (8, 8)) and "color" in exr_contents(f)
    for name in ("a_x1", "b_x2"):  # a sequence.json (written as each sequence completes) only beside all its frames
        if (out / name / "sequence.json").exists():
            assert all((out / name / d / f"{t:04d}.exr").exists() for d in ("input", "reference") for t in range(2))
    run("render", cfg, "--out", out, "--no-progress")
    assert list(out.rglob("*.tmp*")) == []
    a, b = folder_files(tmp_path / "clean"), folder_files(out)
    assert sorted(a) == sorted(b)
    for k in a:
        assert same_arrays(a[k], b[k]) if k.endswith(".exr") else a[k] == b[k], k


# ------------------------------------------------------------------------------------------------ denoise
def test_denoise_killed_and_rerun_equals_an_uninterrupted_denoise(tmp_path, conformance_dir):
    seq = conformance_dir / "room_x1"
    work_s = run("denoise", seq, "--method", "bilateral", "--out", tmp_path / "clean",
                 started=lambda: (tmp_path / "clean.partial" / "0000.exr").exists())
    out = tmp_path / "killed"
    kill_before_done(["denoise", seq, "--method", "bilateral", "--out", out],
                     lambda: (tmp_path / "killed.partial" / "0000.exr").exists(), out, work_s, seed=2)
    run("denoise", seq, "--method", "bilateral", "--out", out, "--overwrite")
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(p.name for p in (tmp_path / "clean").iterdir()) == [f"{i:04d}.exr" for i in range(4)] + ["run.json"]
    for n in names[:-1]:
        assert same_arrays(exr_contents(out / n), exr_contents(tmp_path / "clean" / n)), n
    ra, rb = (json.loads((d / "run.json").read_text()) for d in (tmp_path / "clean", out))
    assert {k: v for k, v in ra.items() if k != "timings"} == {k: v for k, v in rb.items() if k != "timings"}
    assert not (tmp_path / "killed.partial").exists()


# ------------------------------------------------------------------------------------------------ train
def _train_cfg(tmp_path: Path, seq: Path) -> Path:
    cfg = {"model": {"size": "tiny", "scale": 1.0},
           "data": {"train": [str(seq)], "clip_frames": 2, "crop": 16, "batch": 1},
           "optim": {"steps": 6, "lr": 0.003},
           "run": {"checkpoint_every": 2, "val_every": 100, "log_every": 1, "tensorboard": False, "threads": 1}}
    p = tmp_path / "train.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_train_killed_and_resumed_equals_an_uninterrupted_run(tmp_path, conformance_dir):
    cfg = _train_cfg(tmp_path, conformance_dir / "room_x1")
    clean, out = tmp_path / "clean", tmp_path / "killed"
    work_s = run("train", cfg, "--out", clean, started=lambda: (clean / "config.yaml").exists())
    assert kill_during(["train", cfg, "--out", out], lambda: (out / "config.yaml").exists(), 0.8 * work_s, seed=3)
    for p in (out / "checkpoints").glob("*.pt"):  # every checkpoint under its name loads
        torch.load(p, weights_only=False)
    run("train", cfg, "--out", out, "--resume")
    wa = torch.load(clean / "model.pt", weights_only=False)["state_dict"]
    wb = torch.load(out / "model.pt", weights_only=False)["state_dict"]
    assert sorted(wa) == sorted(wb) and all(torch.equal(wa[k], wb[k]) for k in wa)
    steps = [r["step"] for r in map(json.loads, (out / "log.jsonl").read_text().splitlines()) if "kind" not in r]
    assert steps == list(range(1, 7))  # each step logged once


# ------------------------------------------------------------------------------------------------ tune
def test_tune_killed_and_resumed_writes_the_params_of_an_uninterrupted_run(tmp_path, conformance_dir):
    cfg = tmp_path / "tune.yaml"
    cfg.write_text(yaml.safe_dump({
        "method": "svgf", "learn": ["alpha_color", "sigma_l"],
        "data": {"train": [str(conformance_dir / "room_x1")], "clip_frames": 2},
        "optim": {"steps": 4, "lr": 0.1},
        "run": {"checkpoint_every": 2, "log_every": 1, "tensorboard": False, "threads": 1}}))
    clean, out = tmp_path / "clean", tmp_path / "killed"
    run("tune", cfg, "--out", clean, started=lambda: (clean / "config.yaml").exists())
    # the kill lands while the steps run: within 0.8 of the clean run's time from config.yaml to params.yaml (its
    # last write; the process exit after it can take as long again)
    work_s = (clean / "params.yaml").stat().st_mtime - (clean / "config.yaml").stat().st_mtime
    assert kill_during(["tune", cfg, "--out", out], lambda: (out / "config.yaml").exists(), 0.8 * work_s, seed=4)
    assert not (out / "params.yaml").exists()
    run("tune", cfg, "--out", out, "--resume")
    a, b = (yaml.safe_load((d / "params.yaml").read_text()) for d in (clean, out))
    assert a["params"] == b["params"]
    assert a["tuning"]["history"] == b["tuning"]["history"] and len(a["tuning"]["history"]) == 4


# ------------------------------------------------------------------------------------------------ bench
def test_bench_killed_and_rerun_equals_an_uninterrupted_bench(tmp_path, conformance_dir):
    cfg = tmp_path / "bench.yaml"
    cfg.write_text(yaml.safe_dump({
        "sequences": [str(conformance_dir / "room_x1")], "repeats": 1, "memory": False, "flip": False,
        "frame_pngs": False, "live_levels": [],
        "methods": [{"name": "noisy", "method": "noisy"}, {"name": "svgf", "method": "svgf"}]}))
    work_s = run("bench", cfg, "--out", tmp_path / "clean", started=lambda: (tmp_path / "clean.partial").exists())
    out = tmp_path / "killed"
    # a fixed delay lands after the end on a quiet machine: kill within the clean run's own time from its start
    kill_before_done(["bench", cfg, "--out", out], lambda: (tmp_path / "killed.partial").exists(), out, work_s, seed=5)
    assert not out.exists()
    run("bench", cfg, "--out", out, "--overwrite")
    a, b = (json.loads((d / "results.json").read_text())["sequences"]["room_x1"]["methods"]
            for d in (tmp_path / "clean", out))
    assert sorted(a) == sorted(b) == ["noisy", "svgf"]
    for m in a:
        assert a[m]["mean"] == b[m]["mean"] and a[m]["per_frame"] == b[m]["per_frame"], m
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in (tmp_path / "clean").iterdir())
    assert not (tmp_path / "killed.partial").exists()


# ------------------------------------------------------------------------------------------------ export
def test_export_killed_and_rerun_writes_the_graph_of_an_uninterrupted_export(tmp_path):
    """The uninterrupted export of the committed affinity network at scale 1 is the committed
    ``affinity_x1.onnx``, byte for byte (``rtdenoise export models/checkpoints/affinity.pt --out X``)."""
    ckpt = ROOT / "models" / "checkpoints"
    clean = tmp_path / "clean"
    clean.mkdir()
    work_s = run("export", ckpt / "affinity.pt", "--out", clean / "a.onnx", started=lambda: any(clean.glob("a.tmp*.onnx")))
    out = tmp_path / "a.onnx"
    kill_before_done(["export", ckpt / "affinity.pt", "--out", out], lambda: any(tmp_path.glob("a.tmp*.onnx")),
                     out, work_s, seed=6)
    run("export", ckpt / "affinity.pt", "--out", out, "--overwrite")
    assert out.read_bytes() == (ckpt / "affinity_x1.onnx").read_bytes()
    assert list(tmp_path.glob("*.tmp*")) == []  # the rerun removed the killed writer's temporary file
