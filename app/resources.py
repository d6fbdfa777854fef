"""Where the files the installed commands read live: package data, found with ``importlib.resources``, so a wheel
install works outside the source tree (and an editable install reads the source tree's own files).

- ``CHECKPOINTS``: the committed networks (``affinity.pt``, ``affinity_x1.onnx``, ``unet_x1.pt``, ...), package data of
  ``rtdenoise.models``;
- ``CONFIGS``: the shipped configs (``data/``, ``bench/``, ``tune/``, ``train/``, ``tuned/``), package
  ``rtdenoise.configs``;
- ``REPORT_ASSETS``: the bench report's template, CSS and JS and its npm lock file, beside this module;
- ``cache_dir()``: a writable folder for what is built on first use (the report's exported graphs and its
  onnxruntime-web install): ``$RTDENOISE_CACHE``, else ``$XDG_CACHE_HOME/rtdenoise``, else ``~/.cache/rtdenoise``.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

CHECKPOINTS = Path(str(resources.files("rtdenoise.models") / "checkpoints"))
CONFIGS = Path(str(resources.files("rtdenoise.configs")))
REPORT_ASSETS = Path(str(resources.files("rtdenoise.app") / "report"))


def cache_dir() -> Path:
    if os.environ.get("RTDENOISE_CACHE"):
        return Path(os.environ["RTDENOISE_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "rtdenoise"


def shipped_model(path: str | Path) -> Path:
    """``path`` if it exists; else the shipped checkpoint of that file name (``unet_x1.onnx``,
    ``models/checkpoints/small_x1.pt``); else ``path`` unchanged (the caller reports it missing)."""
    p = Path(path)
    if p.exists():
        return p
    shipped = CHECKPOINTS / p.name
    return shipped if shipped.exists() else p
