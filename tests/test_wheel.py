"""The wheel works on its own: built from this tree, installed (not editable) into a fresh virtual environment, its
commands find their shipped files (networks, configs, report assets) from outside the source tree.

The fresh environment gets the wheel with ``--no-deps``; its dependencies (torch 2.13 from the wheel on disk, ...)
are the test environment's, reached through a ``.pth`` line. A ``.pth`` line adds a folder to ``sys.path`` without
running the ``.pth`` files inside it, so the editable install of the test environment stays inactive there: the
test checks that ``rtdenoise`` imports from the fresh environment's site-packages.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE_DIRS = ("rtdenoise", "app", "configs", "data_gen", "denoise", "models", "training", "export")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel, built from a copy of the packaged folders (setuptools writes build/ beside the sources)."""
    src, out = tmp_path_factory.mktemp("src"), tmp_path_factory.mktemp("wheel")
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    for folder in PACKAGE_DIRS:
        shutil.copytree(ROOT / folder, src / folder, ignore=shutil.ignore_patterns("__pycache__", "node_modules"))
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out),
                        str(src)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    (whl,) = out.glob("rtdenoise-*.whl")
    return whl


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory) -> Path:
    env = tmp_path_factory.mktemp("venv") / "env"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env)], check=True, timeout=120)
    py = env / "bin" / "python"
    site = Path(subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())
    # install the wheel by the test environment's pip into the fresh environment's site-packages
    r = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-compile",
                        "--disable-pip-version-check", "--target", str(site), str(wheel)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    (site / "zz_test_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    scripts = env / "bin"
    (scripts / "rtdenoise").write_text(f"#!{py}\nimport sys\nfrom rtdenoise.app.cli import main\nsys.exit(main())\n")
    (scripts / "rtdenoise").chmod(0o755)
    return env


def _run(venv: Path, cwd: Path, *args, timeout=600):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}:/usr/bin:/bin"
    env["RTDENOISE_CACHE"] = str(cwd / "cache")
    return subprocess.run([str(venv / "bin" / "rtdenoise"), *map(str, args)], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_wheel_ships_the_networks_configs_and_report_assets(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for need in ["rtdenoise/models/checkpoints/affinity.pt", "rtdenoise/models/checkpoints/affinity_x1.onnx",
                 "rtdenoise/models/checkpoints/unet_x1.pt", "rtdenoise/models/checkpoints/unet_x2.pt",
                 "rtdenoise/models/checkpoints/unet_x1.onnx", "rtdenoise/app/report/template.html",
                 "rtdenoise/app/report/report.js", "rtdenoise/app/report/package-lock.json",
                 "rtdenoise/configs/data/smoke.yaml", "rtdenoise/configs/tuned/svgf.yaml", "rtdenoise/app/cli.py"]:
        assert need in names, need
    assert not any(n.startswith(("tests/", "docs/", "benchmarks/")) for n in names)


def test_installed_info_runs_outside_the_source_tree(venv, tmp_path):
    r = _run(venv, tmp_path, "info")
    assert r.returncode == 0, r.stderr[-3000:]
    line = next(ln for ln in r.stdout.splitlines() if "checkpoints" in ln)
    assert str(venv) in line and str(ROOT) not in line and "5 .pt" in line, line
    where = subprocess.run([str(venv / "bin" / "python"), "-c", "import rtdenoise; print(rtdenoise.__file__)"],
                           cwd=tmp_path, capture_output=True, text=True, check=True).stdout
    assert where.startswith(str(venv)), where


def test_installed_neural_default_denoises_outside_the_source_tree(venv, tmp_path, conformance_dir):
    r = _run(venv, tmp_path, "denoise", conformance_dir / "room_x1", "--method", "neural", "--out", "den")
    assert r.returncode == 0, r.stderr[-3000:]
    run = json.loads((tmp_path / "den" / "run.json").read_text())
    assert run["model"].startswith(str(venv)) and run["model"].endswith("affinity.pt"), run["model"]
    r = _run(venv, tmp_path, "eval", "den", "--reference", conformance_dir / "room_x1")
    assert r.returncode == 0, r.stderr[-3000:]
    psnr = json.loads((tmp_path / "den" / "metrics.json").read_text())["mean"]["psnr"]
    noisy = _run(venv, tmp_path, "denoise", conformance_dir / "room_x1", "--method", "noisy", "--out", "noisy")
    assert noisy.returncode == 0
    assert _run(venv, tmp_path, "eval", "noisy", "--reference", conformance_dir / "room_x1").returncode == 0
    assert psnr > json.loads((tmp_path / "noisy" / "metrics.json").read_text())["mean"]["psnr"] + 3.0


def test_installed_onnx_model_named_by_its_shipped_file_name(venv, tmp_path, conformance_dir):
    r = _run(venv, tmp_path, "denoise", conformance_dir / "room_x1", "--model", "affinity_x1.onnx", "--out", "onnx")
    assert r.returncode == 0, r.stderr[-3000:]
    run = json.loads((tmp_path / "onnx" / "run.json").read_text())
    assert run["method"] == "onnx" and run["model"].startswith(str(venv)), run["model"]
