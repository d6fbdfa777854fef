"""The one CLI: every subcommand answers --help, eval writes JSON and CSV; and the layering of the packages:
core <- stages (in data-flow order) <- front-end."""

from __future__ import annotations

import ast
import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from rtdenoise.app.cli import COMMANDS, command_module

ROOT = Path(__file__).resolve().parent.parent


def _run(*args):
    return subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", *map(str, args)], capture_output=True, text=True)


@pytest.mark.parametrize("cmd", list(COMMANDS))
def test_every_subcommand_has_help(cmd):
    r = _run(cmd, "--help")
    assert r.returncode == 0, r.stderr
    assert COMMANDS[cmd][1].split()[0] in r.stdout


def test_every_subcommand_module_has_add_arguments_and_run():
    for c in COMMANDS:
        mod = command_module(c)
        assert callable(mod.add_arguments) and callable(mod.run), c


def test_eval_writes_per_frame_json_and_csv(tmp_path, conformance_dir):
    from rtdenoise.output import OutputWriter
    from rtdenoise.sequence import Sequence

    seq = Sequence(conformance_dir / "room_x1")
    w = OutputWriter(tmp_path / "out")
    for i in range(len(seq)):
        w.write(i, seq.frame(i).color)
    w.finish({"method": "noisy", "frames": len(seq)})
    r = _run("eval", tmp_path / "out", "--reference", conformance_dir / "room_x1")
    assert r.returncode == 0, r.stderr
    res = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert len(res["per_frame"]) == 4 and set(res["mean"]) == {"psnr", "ssim", "relmse", "flip", "temporal", "energy",
                                                           "halo_db", "edge_hue"}
    assert 10 < res["mean"]["psnr"] < 20  # 1-spp noise on this room
    rows = list(csv.DictReader(open(tmp_path / "out" / "metrics.csv")))
    assert [int(r["frame"]) for r in rows] == [0, 1, 2, 3]
    assert float(rows[2]["psnr"]) == pytest.approx(res["per_frame"][2]["psnr"])


def test_eval_rejects_output_of_wrong_size(tmp_path, conformance_dir):
    from rtdenoise.output import OutputWriter
    from rtdenoise.sequence import Sequence

    seq = Sequence(conformance_dir / "room_x2")  # 32x32 input, 64x64 references
    w = OutputWriter(tmp_path / "out")
    for i in range(len(seq)):
        w.write(i, seq.frame(i).color)
    w.finish({"method": "noisy", "frames": len(seq)})
    r = _run("eval", tmp_path / "out", "--reference", conformance_dir / "room_x2")
    assert r.returncode == 1 and "expected 64x64" in r.stderr and "Traceback" not in r.stderr


STAGES = ["data_gen", "denoise", "models", "training", "export"]  # data flows this way only
FRONT_END = "app"  # rtdenoise.app: the CLI, bench, report, demo; on top of everything


def _imports(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports (relative imports resolved against its package)."""
    pkg = ["rtdenoise"] + ([] if path.parent.name == "rtdenoise" else [path.parent.relative_to(ROOT).parts[0]])
    pkg += list(path.parent.relative_to(ROOT).parts[1:])
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = pkg[:len(pkg) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            names.add(mod)
            names.update(f"{mod}.{a.name}" for a in node.names)  # from . import x
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return names


def _layer(name: str) -> str | None:
    parts = name.split(".")
    if parts[0] != "rtdenoise":
        return None
    if len(parts) > 1 and parts[1] in STAGES + [FRONT_END]:
        return parts[1]
    return "core"


def _modules(folder: str):
    return sorted((ROOT / folder).rglob("*.py"))


def test_layering_names_every_package():
    """Every package folder is the core, a stage or the front-end (a new folder must be placed in the order)."""
    mapped = {"rtdenoise", *STAGES, FRONT_END, "configs"}
    pyproject = (ROOT / "pyproject.toml").read_text()
    for folder in mapped - {"rtdenoise"}:
        assert f'= "{folder}"' in pyproject, folder
    import re

    dirs = set(re.findall(r'"rtdenoise\.[a-z_]+" = "([a-z_]+)"', pyproject))
    assert dirs == mapped - {"rtdenoise"}


@pytest.mark.parametrize("layer", ["core"] + STAGES + [FRONT_END])
def test_layering(layer):
    """The core imports no stage and not the front-end; a stage imports the core and earlier stages only; nothing
    imports the front-end but the front-end."""
    folder = "rtdenoise" if layer == "core" else layer
    order = ["core"] + STAGES + [FRONT_END]
    allowed = set(order[:order.index(layer) + 1])
    for py in _modules(folder):
        for name in _imports(py):
            target = _layer(name)
            assert target is None or target in allowed, f"{py.relative_to(ROOT)} ({layer}) imports {name} ({target})"


def test_stages_import_under_one_namespace():
    import rtdenoise.denoise, rtdenoise.models, rtdenoise.training, rtdenoise.data_gen, rtdenoise.export  # noqa: E401

    assert Path(rtdenoise.denoise.__file__).parent == ROOT / "denoise"
    assert Path(rtdenoise.training.__file__).parent == ROOT / "training"
