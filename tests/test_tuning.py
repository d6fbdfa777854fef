"""Gradient-descent tuning of the classical filters: true gradients through the history, NaN safety, output
readable by `rtdenoise denoise --params`."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest
import torch
import yaml

from rtdenoise.sequence import Sequence
from rtdenoise.training.losses import DenoiseLoss, LossConfig
from rtdenoise.training.tune import TunableFilter, TuneConfig, clip_loss, load_clip, tune

pytestmark = pytest.mark.slow


def _cfg(tmp_path, seq, method="svgf", **kw):
    return TuneConfig.model_validate({
        "method": method, "data": {"train": [str(seq)], "val": [str(seq)], "clip_frames": 4},
        "optim": {"steps": 4, "lr": 0.1},
        "run": {"out": str(tmp_path / "tune"), "checkpoint_every": 2, "log_every": 1, "tensorboard": False}, **kw})


@pytest.fixture(scope="module")
def small_seq(render_sequence):
    return render_sequence("smoke", frames=4, output_size=(16, 16), scale=1)


# The reprojection tolerances are left out: their soft tests feed a hard fallback (3x3 search / reset), so the loss
# jumps as they move and finite differences do not converge (docs/TUNING.md). alpha_* start above 1/h so that they
# act within the 4 frames.
LEARN = {
    "svgf": (["alpha_color", "alpha_moments", "sigma_l", "sigma_z", "sigma_n"], {"alpha_color": 0.6, "alpha_moments": 0.7}),
    "relax": (["clamp_sigma_scale", "depth_threshold", "lobe_angle_fraction", "phi_luminance_diffuse",
               "phi_luminance_specular", "roughness_fraction"], {}),
}


@pytest.mark.parametrize("method", ["svgf", "relax"])
def test_finite_differences_match_autograd_for_every_tuned_knob(small_seq, tmp_path, method):
    learn, init = LEARN[method]
    init_file = tmp_path / "init.yaml"
    init_file.write_text(yaml.safe_dump({"method": method, "params": init}))
    torch.set_default_dtype(torch.float64)
    try:
        cfg = _cfg(tmp_path, small_seq, method, loss={"perceptual_weight": 0.0}, learn=learn, init=str(init_file))
        filt = TunableFilter(cfg).double()
        seq = Sequence(small_seq)
        frames, refs = load_clip(seq, 0, 4, filt.channels(seq))
        frames = [f.to(dtype=torch.float64) for f in frames]
        refs = [r.double() for r in refs]
        for f in frames:
            f.extras.update(seq.frame_extras())
        loss_fn = DenoiseLoss(LossConfig(perceptual_weight=0.0, temporal_weight=0.25))
        loss, _ = clip_loss(filt, frames, refs, loss_fn, 1.0)
        loss.backward()
        checked = 0
        for name, raw in filt.raw.items():
            g = raw.grad.item()
            h = 1e-5
            with torch.no_grad():
                raw += h
                lp = clip_loss(filt, frames, refs, loss_fn, 1.0)[0].item()
                raw -= 2 * h
                lm = clip_loss(filt, frames, refs, loss_fn, 1.0)[0].item()
                raw += h
            fd = (lp - lm) / (2 * h)
            assert math.isfinite(g)
            assert abs(fd - g) <= 1e-4 * max(abs(fd), abs(g)) + 1e-10, f"{method}.{name}: autograd {g:.6g} vs FD {fd:.6g}"
            checked += g != 0
        assert checked >= len(filt.raw) - 1  # at most one knob without signal on 4 frames (ReLAX's history clamp)
    finally:
        torch.set_default_dtype(torch.float32)


def test_tuning_lowers_the_loss_and_writes_params_denoise_reads(small_seq, tmp_path):
    r = tune(_cfg(tmp_path, small_seq, optim={"steps": 6, "lr": 0.1}))
    assert r["last_loss"] < r["first_loss"]
    doc = yaml.safe_load((tmp_path / "tune" / "params.yaml").read_text())
    assert doc["method"] == "svgf" and all(math.isfinite(v) for v in doc["params"].values() if isinstance(v, float))
    out = subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", "denoise", str(small_seq), "--method", "svgf",
                          "--params", str(tmp_path / "tune" / "params.yaml"), "--out", str(tmp_path / "den")],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    assert (tmp_path / "den" / "0003.exr").exists()


def test_a_firefly_run_neither_crashes_nor_writes_nan(small_seq, tmp_path):
    import shutil

    import numpy as np

    from rtdenoise.exr import read_exr, write_exr
    from rtdenoise.channels import CHANNELS

    bad = tmp_path / "firefly"
    shutil.copytree(small_seq, bad)
    for i in range(4):
        p = bad / "input" / f"{i:04d}.exr"
        c = read_exr(p, [n for n in Sequence(bad).channels])
        c["color"][:, 5, 5] = 1e6
        c["color"][:, 9, 2] = np.inf
        c["diffuse"] = c["color"] - c["specular"] - c["emission"]
        write_exr(p, c)
    r = tune(_cfg(tmp_path, bad, optim={"steps": 3, "lr": 10.0}))
    doc = yaml.safe_load((tmp_path / "tune" / "params.yaml").read_text())
    assert all(math.isfinite(v) for v in doc["params"].values() if isinstance(v, float))
    assert r["steps"] == 3
