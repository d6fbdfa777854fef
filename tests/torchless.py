"""Run a snippet in a fresh Python that cannot import torch, with ``export/runtime.py`` importable as ``runtime``:
what an engine's process has (numpy + onnxruntime only)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

_PRELUDE = f"""
import sys, builtins
real = builtins.__import__
def guard(name, *a, **k):
    if name == 'torch' or name.startswith('torch.'):
        raise ImportError('torch is blocked in this test')
    return real(name, *a, **k)
builtins.__import__ = guard
import numpy as np
sys.path.insert(0, {str(Path(__file__).resolve().parents[1] / 'export')!r})
import runtime  # export/runtime.py alone: numpy + onnxruntime
"""


def run_without_torch(body: str) -> None:
    """Run ``body`` after the guard; it must end without error, print ``ok``, and never have loaded torch."""
    code = _PRELUDE + body + "\nassert 'torch' not in sys.modules\nprint('ok')\n"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr[-2000:]
