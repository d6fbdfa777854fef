"""`rtdenoise validate` on real folders: accepts the independent conformance renders, catches broken copies."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from rtdenoise.exr import read_exr, write_exr
from rtdenoise.sequence import Sequence
from rtdenoise.validate import validate_sequence


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", "validate", *map(str, args)], capture_output=True, text=True)


def test_validate_accepts_both_conformance_sequences(conformance_dir):
    r = _cli(conformance_dir / "room_x1", conformance_dir / "room_x2")
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.count(": OK (4 frames checked)") == 2
    rep = validate_sequence(conformance_dir / "room_x1")
    assert rep.stats["median projection error (px)"] < 0.01


def _edit(path, fn):
    c = read_exr(path, Sequence(path.parent.parent).meta.channels)  # the sequence's channels (some are optional)
    fn(c)
    write_exr(path, c)


def test_validate_catches_wrong_channel_size(room_copy):
    p = room_copy / "input" / "0002.exr"
    _edit(p, lambda c: c.update({k: v[:, :, :63].copy() for k, v in c.items()}))
    r = _cli(room_copy)
    assert r.returncode == 1
    assert "0002.exr: image is 63x64, expected 64x64" in r.stdout


def test_validate_catches_nan_normal(room_copy):
    p = room_copy / "input" / "0001.exr"

    def poison(c):
        c["normal"][2, 10, 20] = np.nan

    _edit(p, poison)
    r = _cli(room_copy)
    assert r.returncode == 1
    assert "0001.exr: G-buffer channel 'normal' holds 1 NaN/Inf" in r.stdout


def test_validate_catches_missing_frame(room_copy):
    (room_copy / "input" / "0003.exr").unlink()
    r = _cli(room_copy)
    assert r.returncode == 1
    assert "0003.exr: frame 3 of 4 is missing" in r.stdout


def test_validate_catches_non_unit_normals(room_copy):
    _edit(room_copy / "input" / "0000.exr", lambda c: c.__setitem__("normal", c["normal"] * 1.5))
    rep = validate_sequence(room_copy)
    assert not rep.ok and any("not unit length" in p for p in rep.problems)


def test_validate_catches_flipped_jitter_convention(room_copy):
    """A producer that stores jitter with the wrong sign is off by up to a pixel: projection check fails."""
    import json

    m = json.loads((room_copy / "sequence.json").read_text())
    for f in m["per_frame"]:
        f["jitter"] = [-f["jitter"][0], -f["jitter"][1]]
    (room_copy / "sequence.json").write_text(json.dumps(m))
    rep = validate_sequence(room_copy)
    assert any("projected with the frame's camera" in p for p in rep.problems), rep.summary()


def test_validate_catches_broken_lobe_split(room_copy):
    _edit(room_copy / "input" / "0001.exr", lambda c: c.__setitem__("specular", c["specular"] * 0.5))
    rep = validate_sequence(room_copy)
    assert any("color != diffuse + specular + emission" in p for p in rep.problems)
