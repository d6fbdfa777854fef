"""``compile``: a classical method run torch.compile'd gives the eager outputs, and its compile time is reported
apart from the per-frame times (docs/ENGINE.md, "Classical filters on CPU")."""

from __future__ import annotations

import subprocess
import sys

import pytest

from rtdenoise.app.methods import run_method
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")


def test_compiled_bilateral_equals_eager_and_reports_its_compile_time(conformance_dir):
    seq = Sequence(conformance_dir / "room_x1")
    frames, desc = run_method("bilateral", seq)
    eager = [out for _, out, _ in frames]
    frames, desc = run_method("bilateral", seq, compile_step=True)
    compiled = [(out, ms) for _, out, ms in frames]
    assert desc["compiled"] and desc["compile_s"] > 0
    assert len(compiled) == len(eager) == len(seq)
    for (out, ms), ref in zip(compiled, eager):
        assert float((out - ref).abs().max()) <= 1e-5 * float(ref.abs().max())
        assert ms < 1e3 * desc["compile_s"]  # the timed frames hold no compilation


def test_denoise_compile_is_refused_for_a_network(tmp_path, conformance_dir):
    r = subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", "denoise", str(conformance_dir / "room_x1"),
                        "--method", "neural", "--compile", "--out", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "--compile applies to the classical methods" in r.stderr
    assert not (tmp_path / "out").exists()
