"""What each command does on bad input and over existing results (docs/ARCHITECTURE.md "Failure behaviour"):
a finished run or another run's output is never overwritten without --overwrite, --resume never starts from
scratch by mistake, configs are checked whole before any work, errors are one line, and a failed run leaves
nothing behind."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
import yaml

from rtdenoise.errors import ConfigError, FormatError, NothingToResumeError, OutputExistsError

ROOT = Path(__file__).resolve().parents[1]


def cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout)


def one_line_error(r, *needles):
    """rc 1, one ``rtdenoise CMD: error:`` line on stderr that holds every needle, no traceback (progress bars and
    OpenEXR's own diagnostics may be there too)."""
    lines = [l for l in r.stderr.splitlines() if l.startswith("rtdenoise ")]
    assert r.returncode == 1, (r.returncode, r.stderr[-2000:])
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr[-2000:]
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def shortened(src: Path, dst: Path, frames: int) -> Path:
    """A real sequence cut to its first ``frames`` frames."""
    shutil.copytree(src, dst)
    meta = json.loads((dst / "sequence.json").read_text())
    for i in range(frames, meta["frames"]):
        for sub in ("input", "reference"):
            (dst / sub / f"{i:04d}.exr").unlink()
    meta["frames"], meta["per_frame"] = frames, meta["per_frame"][:frames]
    (dst / "sequence.json").write_text(json.dumps(meta))
    return dst


# ------------------------------------------------------------------------------------------------ train
def _train_config(tmp_path: Path, seq: Path, out: Path, **run) -> Path:
    cfg = {"model": {"size": "tiny", "scale": 1.0},
           "data": {"train": [str(seq)], "clip_frames": 2, "crop": 16, "batch": 1, "augment": False},
           "optim": {"steps": 3, "lr": 0.003},
           "run": {"out": str(out), "checkpoint_every": 2, "val_every": 100, "log_every": 1, "tensorboard": False,
                   "threads": 1, **run}}
    p = tmp_path / f"train_{out.name}.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_train_refuses_a_finished_run_without_resume_or_overwrite(tmp_path, conformance_dir):
    from rtdenoise.training.config import load_config
    from rtdenoise.training.train import train

    out = tmp_path / "run"
    cfg = load_config(_train_config(tmp_path, conformance_dir / "room_x1", out))
    train(cfg)
    model = (out / "model.pt").read_bytes()
    with pytest.raises(OutputExistsError, match=r"model\.pt, checkpoints to step 3\).*--resume.*--overwrite"):
        train(load_config(_train_config(tmp_path, conformance_dir / "room_x1", out), ["optim.steps=1"]))
    assert (out / "model.pt").read_bytes() == model  # untouched
    assert torch.load(out / "checkpoints" / "latest.pt", weights_only=False)["step"] == 3
    s = train(load_config(_train_config(tmp_path, conformance_dir / "room_x1", out), ["optim.steps=1"]),
              overwrite=True)
    assert s["steps"] == 1 and torch.load(out / "checkpoints" / "latest.pt", weights_only=False)["step"] == 1
    steps = [r["step"] for r in map(json.loads, (out / "log.jsonl").read_text().splitlines()) if "kind" not in r]
    assert steps == [1]  # the old run's log went with it


def test_resume_where_no_run_was_started_is_refused(tmp_path, conformance_dir):
    from rtdenoise.training.config import load_config
    from rtdenoise.training.train import train

    out = tmp_path / "typo"
    with pytest.raises(NothingToResumeError, match=r"typo: no training run there to resume.*without --resume"):
        train(load_config(_train_config(tmp_path, conformance_dir / "room_x1", out)), resume=True)
    assert not out.exists()


def test_resume_with_another_config_is_refused(tmp_path, conformance_dir):
    from rtdenoise.training.config import load_config
    from rtdenoise.training.train import train

    out = tmp_path / "run"
    train(load_config(_train_config(tmp_path, conformance_dir / "room_x1", out, stop_after=1)))
    with pytest.raises(OutputExistsError, match=r"another config \(optim\.lr differ"):
        train(load_config(_train_config(tmp_path, conformance_dir / "room_x1", out), ["optim.lr=0.01"]), resume=True)


def test_each_step_is_logged_once_after_a_resume(tmp_path, conformance_dir):
    """A run killed after logging step 3 but before checkpointing it resumes from step 2 and runs step 3 again:
    log.jsonl must hold it once (the state a SIGKILL between the log write and the checkpoint leaves)."""
    from rtdenoise.training.config import load_config
    from rtdenoise.training.train import train

    out = tmp_path / "run"
    cfg = _train_config(tmp_path, conformance_dir / "room_x1", out)
    train(load_config(cfg, ["optim.steps=4", "run.stop_after=3"]))
    ck = out / "checkpoints"
    (ck / "step_0000003.pt").unlink()
    shutil.copyfile(ck / "step_0000002.pt", ck / "latest.pt")
    with open(out / "log.jsonl", "a") as fh:
        fh.write('{"step": 3, "loss": 0.5')  # a line the kill cut short
    train(load_config(cfg, ["optim.steps=4"]), resume=True)
    recs = [json.loads(l) for l in (out / "log.jsonl").read_text().splitlines()]
    steps = [r["step"] for r in recs if "kind" not in r]
    assert steps == [1, 2, 3, 4]


def test_a_bad_renders_config_is_reported_though_the_data_exists(tmp_path, conformance_dir):
    from rtdenoise.training.config import load_config
    from rtdenoise.training.train import train

    cfg = load_config(_train_config(tmp_path, conformance_dir / "room_x1", tmp_path / "run"),
                      [f"data.renders=[{{config: {tmp_path / 'nosuch.yaml'}, out: {tmp_path}}}]",
                       f"data.val=[{tmp_path / 'nosuch_seq'}]", f"run.init={tmp_path / 'nosuch.pt'}"])
    with pytest.raises(ConfigError) as e:
        train(cfg)
    msg = str(e.value)
    assert "data.renders.0.config" in msg and "nosuch.yaml: no such config file" in msg
    assert "nosuch_seq: no such sequence folder, and no data.renders: entry renders it" in msg
    assert "run.init" in msg and "nosuch.pt: no such model file" in msg
    assert not (tmp_path / "run").exists()


# ------------------------------------------------------------------------------------------------ denoise / eval
def test_denoise_never_mixes_two_runs_in_one_folder(tmp_path, conformance_dir):
    """A 4-frame bilateral output, then a 3-frame SVGF run into the same folder: refused (saying what is there);
    with --overwrite the folder holds exactly the 3 SVGF frames, no stale frame and no stale metrics.json."""
    four = conformance_dir / "room_x1"
    three = shortened(four, tmp_path / "room3", 3)
    out = tmp_path / "out"
    assert cli("denoise", four, "--method", "bilateral", "--out", out).returncode == 0
    assert cli("eval", out, "--reference", four, "--no-flip").returncode == 0
    r = cli("denoise", three, "--method", "svgf", "--out", out)
    one_line_error(r, str(out), "method 'bilateral', 4 frames", "--overwrite")
    assert json.loads((out / "run.json").read_text())["method"] == "bilateral"
    r = cli("denoise", three, "--method", "svgf", "--out", out, "--overwrite")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["0000.exr", "0001.exr", "0002.exr", "run.json"]
    run = json.loads((out / "run.json").read_text())
    assert run["method"] == "svgf" and run["frames"] == 3
    assert not (tmp_path / "out.partial").exists()


def test_eval_refuses_an_unfinished_output_or_one_of_another_length(tmp_path, conformance_dir):
    from rtdenoise.output import OutputWriter
    from rtdenoise.sequence import Sequence

    seq = Sequence(conformance_dir / "room_x1")
    w = OutputWriter(tmp_path / "out")
    for i in range(len(seq)):
        w.write(i, seq.frame(i).color)
    one_line_error(cli("eval", tmp_path / "out", "--reference", seq.path, "--no-flip"), "no run.json")
    w.finish({"method": "noisy", "frames": 4})
    w.write(4, seq.frame(0).color)  # a stale fifth frame
    one_line_error(cli("eval", tmp_path / "out", "--reference", seq.path, "--no-flip"),
                   "holds 5 frames (0000..0004.exr)", "has 4")
    assert not (tmp_path / "out" / "metrics.json").exists()


def test_a_failed_denoise_leaves_nothing(tmp_path, conformance_dir):
    seq = tmp_path / "room"
    shutil.copytree(conformance_dir / "room_x1", seq)
    f = seq / "input" / "0002.exr"
    f.write_bytes(f.read_bytes()[:5000])  # frame 2 cut short: frames 0-1 are denoised before it fails
    out = tmp_path / "out"
    one_line_error(cli("denoise", seq, "--method", "bilateral", "--out", out), "0002.exr")
    assert not out.exists() and not (tmp_path / "out.partial").exists()


def test_a_missing_model_file_is_named(tmp_path, conformance_dir):
    r = cli("denoise", conformance_dir / "room_x1", "--model", tmp_path / "nosuch.pt", "--out", tmp_path / "o")
    one_line_error(r, "nosuch.pt: no such model file")


# ------------------------------------------------------------------------------------------------ bench / tune
def test_bench_lists_every_config_problem_before_any_method_runs(tmp_path, conformance_dir):
    methods = [{"name": "noisy", "method": "noisy"}, {"name": "svgf", "method": "svgf"},
               {"name": "typo", "method": "svgff"},
               {"name": "bad-override", "method": "asvgf", "overrides": {"adaptive_levelz": False}},
               {"name": "bad-params", "method": "relax", "params": str(tmp_path / "nosuch.yaml")},
               {"name": "no-model", "method": "onnx"}]
    cfg = tmp_path / "bench.yaml"
    cfg.write_text(yaml.safe_dump({"sequences": [str(conformance_dir / "room_x1")], "methods": methods,
                                   "memory": False, "flip": False, "frame_pngs": False, "live_levels": []}))
    out = tmp_path / "bench"
    t = time.perf_counter()
    line = one_line_error(cli("bench", cfg, "--out", out), str(cfg), "methods.2(typo).method: 'svgff' is not one of",
                          "adaptive_levelz", "methods.4(bad-params).params", "nosuch.yaml: no such params file",
                          "methods.5(no-model).model: method onnx needs a model")
    assert time.perf_counter() - t < 60, line  # nothing ran (a bench of these methods takes minutes here)
    assert not out.exists() and not (tmp_path / "bench.partial").exists()


def test_bench_rows_may_share_a_name_only_on_disjoint_scales(conformance_dir):
    """A row such as the U-Net's (unet_x1 at 1x, unet_x2 at 2x) is one name over two specs; the same scale twice
    is an error. No committed bench config names a row twice."""
    from rtdenoise.app.bench import BenchConfig, config_problems, load_bench_config

    def problems(methods):
        cfg = BenchConfig.model_validate({"sequences": [str(conformance_dir / "room_x1")], "methods": methods})
        return [p for p in config_problems(cfg) if p.startswith("methods")]

    unet = [{"name": "unet", "method": "neural", "model": "unet_x1.pt", "scales": [1.0]},
            {"name": "unet", "method": "neural", "model": "unet_x2.pt", "scales": [2.0]}]
    assert problems(unet) == []
    clash = [unet[0], {**unet[1], "scales": [1.0, 2.0]}]
    assert problems(clash) and "same scales" in problems(clash)[0]
    assert problems([unet[0], {**unet[1], "scales": None}])
    for path in sorted((ROOT / "configs" / "bench").glob("*.yaml")):
        cfg = load_bench_config(path)
        assert [p for p in config_problems(cfg) if "used twice" in p] == [], path


def test_tune_and_bench_set_have_help_text():
    for cmd in ("tune", "bench"):
        r = cli(cmd, "--help")
        assert "override a config value" in r.stdout, (cmd, r.stdout)


def test_tune_with_an_unknown_knob_fails_in_one_line_and_leaves_nothing(tmp_path):
    out = tmp_path / "tune"
    r = cli("tune", ROOT / "configs/tune/smoke.yaml", "--out", out, "--set", "learn=[sigma_l, sigma_q]",
            "--set", "bounds={alpha_zz: [0, 1]}")
    one_line_error(r, "configs/tune/smoke.yaml", "['sigma_q'] are not continuous knobs of svgf",
                   "bounds: ['alpha_zz']")
    assert not out.exists()


# ------------------------------------------------------------------------------------------------ render
RENDER = """
defaults: {family: smoke, frames: 2, output_size: [16, 16], spp: 1, reference_spp: 4, max_depth: 3}
sequences:
  - {name: a_x1, scale: 1}
"""


def test_render_names_a_missing_or_broken_scene_file_in_one_line(tmp_path):
    cfg = tmp_path / "r.yaml"
    cfg.write_text(RENDER)
    one_line_error(cli("render", cfg, "--out", tmp_path / "o", "--scene", tmp_path / "nosuch.xml"),
                   "nosuch.xml: no such file")
    broken = tmp_path / "broken.xml"
    broken.write_text('<scene version="3.0.0"><shape type="sphere"><bsdf type="diffuse"/></shape>')
    xml = tmp_path / "x.yaml"
    xml.write_text(RENDER.replace("family: smoke", "family: xml, camera: {path: static}") +
                   "  - {name: b_x1, family: smoke, params: {nosuch: 1}}\n")
    one_line_error(cli("render", xml, "--out", tmp_path / "o", "--scene", broken),
                   "broken.xml: Mitsuba cannot load it", "line 1")
    xml.write_text(xml.read_text().replace("family: xml, camera: {path: static}", "family: smoke"))
    one_line_error(cli("render", xml, "--out", tmp_path / "o"), "b_x1", "unknown params ['nosuch']")
    assert not (tmp_path / "o").exists()


def test_render_refuses_a_folder_of_another_config_and_overwrite_renders_it_again(tmp_path):
    cfg = tmp_path / "r.yaml"
    cfg.write_text(RENDER)
    out = tmp_path / "o"
    assert cli("render", cfg, "--out", out, "--no-progress").returncode == 0
    cfg.write_text(RENDER.replace("frames: 2", "frames: 3").replace("reference_spp: 4", "reference_spp: 2"))
    one_line_error(cli("render", cfg, "--out", out, "--no-progress"), "a_x1 holds frames of another render",
                   "config.frames", "config.reference_spp", "--overwrite")
    assert json.loads((out / "a_x1" / "sequence.json").read_text())["frames"] == 2
    assert cli("render", cfg, "--out", out, "--no-progress", "--overwrite").returncode == 0
    meta = json.loads((out / "a_x1" / "sequence.json").read_text())
    assert meta["frames"] == 3 and meta["reference_spp"] == 2


def test_ctrl_c_during_render_is_one_line_and_exit_130(tmp_path):
    cfg = tmp_path / "r.yaml"
    cfg.write_text(RENDER.replace("frames: 2", "frames: 40").replace("reference_spp: 4", "reference_spp: 64"))
    out = tmp_path / "o"
    p = subprocess.Popen([sys.executable, "-m", "rtdenoise.app.cli", "render", str(cfg), "--out", str(out),
                          "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (out / "a_x1" / "input" / "0000.exr").exists() and time.time() < deadline:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err[-2000:]
    lines = [l for l in err.splitlines() if l.strip()]
    assert "Traceback" not in err and lines == ["rtdenoise render: interrupted (files under their final names are complete; docs/ARCHITECTURE.md "
                     "\"Failure behaviour\")"], err[-2000:]


def test_ctrl_c_inside_a_deferred_block_is_recorded_and_raised_at_the_next_check(monkeypatch):
    """Inside a deferred block (the render loop) SIGINT never raises inside a native call (where Dr.Jit may turn it
    into a crash): it is recorded and the loop's next check raises; outside one it raises at once."""
    from rtdenoise import interrupt

    previous = signal.getsignal(signal.SIGINT)
    monkeypatch.setattr(interrupt, "_requested", False)
    try:
        interrupt.install("render")
        with interrupt.deferred():
            os.kill(os.getpid(), signal.SIGINT)  # the handler runs here and must not raise
            time.sleep(0.01)
            assert interrupt.requested()
            with pytest.raises(KeyboardInterrupt):
                interrupt.check()
        monkeypatch.setattr(interrupt, "_requested", False)
        with pytest.raises(KeyboardInterrupt):  # outside a deferred block Ctrl-C raises at once
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.01)
        assert interrupt.requested()
    finally:
        signal.signal(signal.SIGINT, previous)


# ------------------------------------------------------------------------------------------------ sequence.json
def test_sequence_json_types_are_strict(room_copy):
    from rtdenoise.sequence import Sequence

    meta = json.loads((room_copy / "sequence.json").read_text())
    for change, key in ((lambda m: m["per_frame"][0]["camera"].__setitem__("fov_x", "50"), "per_frame.0.camera.fov_x"),
                        (lambda m: m["contents"].__setitem__("specular", 1), "contents.specular"),
                        (lambda m: m.__setitem__("spp", 1.0), "spp")):
        bad = json.loads(json.dumps(meta))
        change(bad)
        (room_copy / "sequence.json").write_text(json.dumps(bad))
        with pytest.raises(FormatError, match=rf"sequence\.json: {key}: "):
            Sequence(room_copy)
    meta["scale"] = 1  # an integer for a float key is a number
    (room_copy / "sequence.json").write_text(json.dumps(meta))
    assert Sequence(room_copy).meta.scale == 1.0


def test_validate_flags_frames_beyond_the_listed_count(room_copy):
    from rtdenoise.validate import validate_sequence

    shutil.copyfile(room_copy / "input" / "0003.exr", room_copy / "input" / "0004.exr")
    rep = validate_sequence(room_copy, check_references=False)
    assert not rep.ok and any("1 files beyond the 4 frames" in p and "0004.exr" in p for p in rep.problems)




def test_a_killed_writers_temporary_files_are_removed_and_a_live_ones_kept(tmp_path):
    """``staged_file`` removes ``NAME.tmp<pid>SUFFIX`` and what a writer derives from it (the ONNX optimiser's
    ``NAME.tmp<pid>.opt.onnx``) when ``pid`` has ended, and keeps them while it runs."""
    from rtdenoise.atomic import staged_file

    ended = subprocess.Popen([sys.executable, "-c", "pass"])
    ended.wait()
    stale = [tmp_path / f"a.tmp{ended.pid}.onnx", tmp_path / f"a.tmp{ended.pid}.opt.onnx"]
    live = [tmp_path / f"a.tmp{os.getppid()}.onnx", tmp_path / f"a.tmp{os.getppid()}.opt.onnx"]
    other = tmp_path / "a.tmpx.onnx"  # not a writer's name: left alone
    for p in stale + live + [other]:
        p.write_bytes(b"x")
    with staged_file(tmp_path / "a.onnx") as tmp:
        tmp.write_bytes(b"graph")
    assert (tmp_path / "a.onnx").read_bytes() == b"graph"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["a.onnx", other.name] + [p.name for p in live])
