"""Config-driven training: strict configs, a short run lowers the loss, resume is exact, DDP ranks agree."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml

from rtdenoise.errors import ConfigError, TrainingCollapsed
from rtdenoise.training.config import load_config
from rtdenoise.training.train import train


def _config(tmp_path: Path, seq: Path, **over) -> Path:
    cfg = {
        "model": {"size": "tiny", "scale": 1.0},
        "data": {"train": [str(seq)], "val": [str(seq)], "clip_frames": 3, "crop": 32, "batch": 2},
        "optim": {"steps": 8, "lr": 0.003},
        "run": {"out": str(tmp_path / "run"), "checkpoint_every": 4, "val_every": 8, "log_every": 1, "tensorboard": False},
    }
    for k, v in over.items():
        sec, key = k.split(".")
        cfg[sec][key] = v
    tmp_path.mkdir(parents=True, exist_ok=True)
    p = tmp_path / "train.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_unknown_or_mistyped_key_is_named(tmp_path, conformance_dir):
    p = _config(tmp_path, conformance_dir / "room_x1")
    with pytest.raises(ConfigError, match=r"optim\.stpes: Extra inputs are not permitted"):
        load_config(p, ["optim.stpes=3"])
    with pytest.raises(ConfigError, match=r"data\.batch: Input should be a valid integer"):
        load_config(p, ["data.batch=two"])
    with pytest.raises(ConfigError, match=r"loss.*temporal_form"):
        load_config(p, ["loss.temporal_form=sideways"])
    assert load_config(p, ["optim.steps=3"]).optim.steps == 3


def test_short_run_lowers_the_loss_and_saves_everything(tmp_path, conformance_dir):
    cfg = load_config(_config(tmp_path, conformance_dir / "room_x1"), ["optim.steps=20", "run.log_every=20",
                                                                        f"data.test=[{conformance_dir / 'room_x1'}]"])
    s = train(cfg)
    log = [json.loads(l) for l in (tmp_path / "run" / "log.jsonl").read_text().splitlines()]
    losses = [r["loss"] for r in log if "loss" in r and "kind" not in r]
    first, last = losses[0], sum(losses[-1:]) / 1
    assert s["last_loss"] < 0.8 * s["first_loss"], s
    assert (tmp_path / "run" / "model.pt").exists() and (tmp_path / "run" / "config.yaml").exists()
    assert (tmp_path / "run" / "checkpoints" / "latest.pt").exists()
    assert any(r.get("kind") == "val/room_x1" and r["psnr"] > 10 for r in log)
    # the test split is scored beside val (the same sequence here: a 1x model), each with its mean, and drawn
    for split, name in (("val", "room_x1"), ("test", "room_x1")):
        per_seq = [r for r in log if r.get("kind") == f"{split}/{name}"]
        mean = [r for r in log if r.get("kind") == f"{split}/mean"]
        assert per_seq and mean and mean[-1]["psnr"] == pytest.approx(per_seq[-1]["psnr"]), split
    png = tmp_path / "run" / "curves.png"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert first > 0 and last > 0


def test_resumed_run_equals_uninterrupted_run(tmp_path, conformance_dir):
    seq = conformance_dir / "room_x1"
    a = load_config(_config(tmp_path / "a", seq), [f"run.out={tmp_path / 'a' / 'run'}"])
    train(a)
    b = load_config(_config(tmp_path / "b", seq), [f"run.out={tmp_path / 'b' / 'run'}", "run.stop_after=3"])
    s1 = train(b)
    assert s1["finished"] is False and s1["steps"] == 3
    b2 = load_config(_config(tmp_path / "b", seq), [f"run.out={tmp_path / 'b' / 'run'}"])
    s2 = train(b2, resume=True)
    assert s2["start"] == 3 and s2["finished"]
    wa = torch.load(tmp_path / "a" / "run" / "model.pt", weights_only=False)["state_dict"]
    wb = torch.load(tmp_path / "b" / "run" / "model.pt", weights_only=False)["state_dict"]
    for k in wa:
        assert torch.equal(wa[k], wb[k]), k


def test_a_collapsed_network_stops_training_with_a_named_cause(tmp_path, conformance_dir):
    """The failure that broke the first `small` runs: a kernel softmax saturated onto one candidate gives exactly
    zero gradients for ever. Saturate it on purpose (head logit of the warped history at 1e4) and train."""
    from rtdenoise.models.config import ModelConfig
    from rtdenoise.models.infer import save_model
    from rtdenoise.models.network import RecurrentDenoiser

    model = RecurrentDenoiser(ModelConfig(size="tiny"))
    with torch.no_grad():
        model.head.bias[0] = 1e4
    save_model(tmp_path / "saturated.pt", model)
    seq = conformance_dir / "room_x1"
    cfg = load_config(_config(tmp_path, seq), [f"run.init={tmp_path / 'saturated.pt'}", "optim.stall_steps=3"])
    with pytest.raises(TrainingCollapsed, match=r"exactly 0 for 3 steps \(to step 3\).*lower optim\.lr"):
        train(cfg)
    # a healthy start is not stopped by the check
    ok = load_config(_config(tmp_path / "ok", seq), [f"run.out={tmp_path / 'ok' / 'run'}", "optim.stall_steps=3"])
    assert train(ok)["finished"]


@pytest.mark.slow
def test_two_process_ddp_keeps_weights_equal_across_ranks(tmp_path, conformance_dir):
    p = _config(tmp_path, conformance_dir / "room_x1", **{"optim.steps": 4, "data.batch": 1})
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    r = subprocess.run([sys.executable, "-m", "torch.distributed.run", "--nproc_per_node", "2", "--master_port", "29533",
                        "-m", "rtdenoise.app.cli", "train", str(p)], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    log = [json.loads(l) for l in (tmp_path / "run" / "log.jsonl").read_text().splitlines()]
    summary = [x for x in log if x.get("kind") == "summary"][-1]
    assert summary["ranks"] == 2
    assert summary["rank_weight_disagreement"] == 0.0
