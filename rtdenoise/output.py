"""Denoiser output folders (format v1): ``NNNN.exr`` with ``color`` at output_size, ``run.json``, optional PNGs."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import torch

from .errors import FormatError, MissingFrameError
from .exr import read_exr, write_exr
from .sequence import frame_name, write_json_atomic


def tonemap_srgb(x: torch.Tensor | np.ndarray) -> np.ndarray:
    """HDR linear -> display: Reinhard x/(1+x) per channel, then the sRGB encoding; NaN/Inf -> 0."""
    x = np.nan_to_num(np.asarray(x, dtype=np.float32), nan=0.0, posinf=1e9, neginf=0.0)
    y = np.clip(x, 0, None) / (1.0 + np.clip(x, 0, None))
    return np.where(y <= 0.0031308, 12.92 * y, 1.055 * np.power(y, 1 / 2.4) - 0.055)


def save_png(path: str | os.PathLike, image_chw: torch.Tensor | np.ndarray, tonemap: bool = True) -> None:
    """Write (C, H, W) or (1, C, H, W) as 8-bit PNG; HDR is tonemapped (x/(1+x), sRGB)."""
    from PIL import Image

    a = image_chw.detach().cpu().float().numpy() if isinstance(image_chw, torch.Tensor) else np.asarray(image_chw)
    if a.ndim == 4:
        a = a[0]
    a = tonemap_srgb(a) if tonemap else np.clip(np.nan_to_num(a), 0, 1)
    if a.shape[0] == 1:
        a = np.repeat(a, 3, 0)
    img = (np.clip(a.transpose(1, 2, 0), 0, 1) * 255 + 0.5).astype(np.uint8)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(img).save(path)


class OutputWriter:
    """Writes a denoiser run: frames, ``run.json`` (method, params, timings; written last: a folder without it is
    unfinished) and optional PNG previews."""

    def __init__(self, path: str | os.PathLike, preview: bool = False):
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)
        self.preview = preview

    def write(self, index: int, color: torch.Tensor) -> None:
        arr = color.detach().cpu().float()
        write_exr(self.path / frame_name(index), {"color": arr[0].numpy() if arr.ndim == 4 else arr.numpy()})
        if self.preview:
            save_png(self.path / "preview" / f"{index:04d}.png", arr)

    def finish(self, run: dict[str, Any]) -> None:
        write_json_atomic(self.path / "run.json", run)


def read_output(path: str | os.PathLike, index: int, size: tuple[int, int] | None = None) -> torch.Tensor:
    """Read frame ``index`` of a denoiser output folder as (1, 3, H, W) float32."""
    p = Path(path) / frame_name(index)
    if not p.exists():
        raise MissingFrameError(f"{p}: output frame {index} is missing")
    return torch.from_numpy(np.array(read_exr(p, ["color"], size=size)["color"], dtype=np.float32))[None]


def read_run(path: str | os.PathLike) -> dict[str, Any]:
    """The ``run.json`` of a denoiser output folder ({} when it has none)."""
    p = Path(path) / "run.json"
    if not p.exists():
        return {}
    try:
        run = json.loads(p.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise FormatError(f"{p}: not valid JSON ({e})") from None
    if not isinstance(run, dict):
        raise FormatError(f"{p}: expected a JSON object")
    return run
