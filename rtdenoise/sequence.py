"""Frame-sequence format v1: the executable form of docs/FORMAT.md.

A sequence is a folder with ``sequence.json``, ``input/NNNN.exr`` (input_size) and ``reference/NNNN.exr``
(output_size). :class:`Sequence` reads it strictly and lazily (only the channels asked for);
:class:`SequenceWriter` writes it atomically (temp file + rename) so a killed writer leaves no partial frame.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable, Iterator, Literal

import numpy as np
import torch
from pydantic import Field, ValidationError, field_validator, model_validator

from .atomic import write_json_atomic
from .channels import CHANNELS, REFERENCE_CHANNELS, REQUIRED_INPUT_CHANNELS, spec
from .config import Strict
from .errors import MetadataError, MissingChannelError, MissingFrameError, NonFiniteError, UnknownVersionError
from .exr import exr_info, read_exr, write_exr
from .frame import Camera, Frame

FORMAT_NAME = "rtdenoise-sequence"
FORMAT_VERSION = 1
SCALES = (1.0, 1.3, 1.5, 1.7, 2.0, 3.0)


class CameraMeta(Strict):
    to_world: list[list[float]] = Field(description="4x4 row-major camera-to-world, Mitsuba convention")
    fov_x: float = Field(gt=0, lt=180, description="horizontal field of view, degrees")
    near: float = Field(gt=0)
    far: float = Field(gt=0)

    @field_validator("to_world")
    @classmethod
    def _is_4x4(cls, v):
        if len(v) != 4 or any(len(r) != 4 for r in v):
            raise ValueError("to_world must be a 4x4 nested list (row-major)")
        if not all(math.isfinite(x) for r in v for x in r):
            raise ValueError("to_world holds a non-finite value")
        return v


class FrameMeta(Strict):
    camera: CameraMeta
    jitter: tuple[float, float] = Field(description="sub-pixel offset of the primary ray, input pixels, x right, y down")
    seed: int
    time: float

    @field_validator("jitter")
    @classmethod
    def _in_pixel(cls, v):
        if not all(-0.5 <= x <= 0.5 for x in v):
            raise ValueError(f"jitter {list(v)} must lie in [-0.5, 0.5]")
        return v


class Contents(Strict):
    """What the scene needs; methods skip the work a sequence does not need (e.g. specular=False)."""

    specular: bool
    emission: bool
    moving_camera: bool
    moving_objects: bool
    changing_lights: bool


class SequenceMeta(Strict):
    format: str
    version: int
    frames: int = Field(ge=1)
    input_size: tuple[int, int] = Field(description="[W, H] of input/*.exr")
    output_size: tuple[int, int] = Field(description="[W, H] of reference/*.exr")
    scale: float = Field(ge=1.0, description="output / input per axis")
    spp: int = Field(ge=1)
    reference_spp: int = Field(ge=0)
    channels: list[str]
    contents: Contents
    per_frame: list[FrameMeta]
    scene: dict[str, Any] | None = Field(default=None, description="free-form: producer, scene family, config")

    @field_validator("channels")
    @classmethod
    def _known_channels(cls, v):
        unknown = [c for c in v if c not in CHANNELS]
        if unknown:
            raise ValueError(f"unknown channels {unknown}; format v1 has {list(CHANNELS)}")
        missing = [c for c in REQUIRED_INPUT_CHANNELS if c not in v]
        if missing:
            raise ValueError(f"required channels missing from the list: {missing}")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        if len(self.per_frame) != self.frames:
            raise ValueError(f"per_frame has {len(self.per_frame)} entries, frames says {self.frames}")
        for axis, (i, o) in enumerate(zip(self.input_size, self.output_size)):
            if i < 1 or o < 1:
                raise ValueError("input_size and output_size must be positive")
            if abs(i * self.scale - o) > max(1.0, 0.01 * o):
                raise ValueError(
                    f"output_size[{axis}]={o} is not input_size[{axis}]={i} x scale {self.scale} (rounded)"
                )
        return self


def parse_meta(path: Path) -> SequenceMeta:
    """Read and check ``sequence.json``; errors name the file and the key.

    Types are strict: a number is a JSON number (``"50"`` is not 50), a flag is true/false, a count is an integer
    (a float field takes an integer)."""
    try:
        text = path.read_text()
        raw = json.loads(text)
    except FileNotFoundError:
        raise MissingFrameError(f"{path}: no sequence.json (is this a sequence folder?)") from None
    except IsADirectoryError:
        raise MetadataError(f"{path}: is a folder, expected a JSON file") from None
    except UnicodeDecodeError as e:
        raise MetadataError(f"{path}: not UTF-8 text ({e})") from None
    except json.JSONDecodeError as e:
        raise MetadataError(f"{path}: not valid JSON ({e})") from e
    if not isinstance(raw, dict):
        raise MetadataError(f"{path}: expected a JSON object")
    if raw.get("format") != FORMAT_NAME:
        raise UnknownVersionError(f"{path}: format is {raw.get('format')!r}, expected {FORMAT_NAME!r}")
    if raw.get("version") != FORMAT_VERSION:
        raise UnknownVersionError(f"{path}: version {raw.get('version')!r} is not supported (this code reads {FORMAT_VERSION})")
    try:
        return SequenceMeta.model_validate_json(text, strict=True)
    except ValidationError as e:
        lines = [f"{'.'.join(str(x) for x in err['loc'])}: {err['msg']}" for err in e.errors()]
        raise MetadataError(f"{path}: " + "; ".join(lines)) from None


def frame_name(index: int) -> str:
    return f"{index:04d}.exr"


def _to_tensor(arr: np.ndarray, dtype: torch.dtype | None) -> torch.Tensor:
    t = torch.from_numpy(np.array(arr))[None]  # (1, C, H, W); copy: the EXR buffer is read-only
    return t if dtype is None else t.to(dtype)


def check_finite(path: Path, name: str, arr: np.ndarray) -> None:
    if spec(name).gbuffer and not np.isfinite(arr).all():
        bad = int((~np.isfinite(arr)).sum())
        raise NonFiniteError(f"{path}: G-buffer channel {name!r} holds {bad} NaN/Inf values; expected finite")


class Sequence:
    """A format-v1 sequence folder, read lazily.

    >>> seq = Sequence("out/smoke_x1")                       # doctest: +SKIP
    >>> f = seq.frame(0, channels=("color", "albedo"))      # Frame with (1, 3, H, W) tensors
    """

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        self.meta = parse_meta(self.path / "sequence.json")

    def __len__(self) -> int:
        return self.meta.frames

    @property
    def channels(self) -> list[str]:
        return list(self.meta.channels)

    def has(self, name: str) -> bool:
        return name in self.meta.channels

    def input_path(self, index: int) -> Path:
        return self.path / "input" / frame_name(index)

    def reference_path(self, index: int) -> Path:
        return self.path / "reference" / frame_name(index)

    def camera(self, index: int) -> Camera:
        c = self.meta.per_frame[index].camera
        return Camera(
            to_world=torch.tensor([c.to_world], dtype=torch.float64),
            fov_x=torch.tensor([c.fov_x], dtype=torch.float64),
            near=torch.tensor([c.near], dtype=torch.float64),
            far=torch.tensor([c.far], dtype=torch.float64),
        )

    def frame(
        self,
        index: int,
        channels: Iterable[str] | None = None,
        dtype: torch.dtype | None = torch.float32,
        finite_gbuffers: bool = True,
    ) -> Frame:
        """Load input frame ``index`` with only ``channels`` (default: all listed in sequence.json).

        ``dtype=None`` keeps the stored dtype (bit-exact); G-buffers with NaN/Inf raise NonFiniteError.
        """
        if not 0 <= index < self.meta.frames:
            raise IndexError(f"{self.path}: frame {index} out of range 0..{self.meta.frames - 1}")
        names = list(self.meta.channels if channels is None else channels)
        unlisted = [n for n in names if n not in self.meta.channels]
        if unlisted:
            raise MissingChannelError(f"{self.path / 'sequence.json'}: channels {unlisted} are not in this sequence ({self.meta.channels})")
        path = self.input_path(index)
        if not path.exists():
            raise MissingFrameError(f"{path}: frame {index} of {self.meta.frames} is missing")
        arrays = read_exr(path, names, size=self.meta.input_size)
        if finite_gbuffers:
            for n, a in arrays.items():
                check_finite(path, n, a)
        fm = self.meta.per_frame[index]
        return Frame(
            **{n: _to_tensor(a, dtype) for n, a in arrays.items()},
            camera=self.camera(index),
            jitter=torch.tensor([fm.jitter], dtype=torch.float32),
            index=index,
        )

    def frame_extras(self) -> dict:
        """What a method reads of sequence.json besides the channels (``Frame.extras``): ``output_size`` (W, H) and
        ``spp``, the samples per pixel of ``color`` (the cross-bilateral blends toward its input as it grows)."""
        return {"output_size": tuple(self.meta.output_size), "spp": int(self.meta.spp)}

    def reference(self, index: int, channels: Iterable[str] = ("color",), dtype: torch.dtype | None = torch.float32) -> Frame:
        """Load reference frame ``index`` (output_size)."""
        path = self.reference_path(index)
        if not path.exists():
            raise MissingFrameError(f"{path}: reference frame {index} of {self.meta.frames} is missing")
        arrays = read_exr(path, list(channels), size=self.meta.output_size)
        return Frame(**{n: _to_tensor(a, dtype) for n, a in arrays.items()}, camera=self.camera(index), index=index)

    def frames(self, channels: Iterable[str] | None = None, **kw) -> Iterator[Frame]:
        channels = None if channels is None else list(channels)
        for i in range(self.meta.frames):
            yield self.frame(i, channels, **kw)

    def has_references(self) -> bool:
        return all(self.reference_path(i).exists() for i in range(self.meta.frames))


def _as_array(t) -> np.ndarray:
    if isinstance(t, torch.Tensor):
        t = t.detach().cpu()
        if t.ndim == 4:
            if t.shape[0] != 1:
                raise ValueError(f"expected batch size 1 for writing, got {tuple(t.shape)}")
            t = t[0]
        if t.dtype not in (torch.float16, torch.float32):
            t = t.float()
        return t.numpy()
    return np.asarray(t)


class SequenceWriter:
    """Writes a v1 sequence folder; every file goes to a temp name first and is renamed when complete."""

    def __init__(self, path: str | os.PathLike, compression: str = "zip"):
        self.path = Path(path)
        self.compression = compression
        (self.path / "input").mkdir(parents=True, exist_ok=True)

    def write_meta(self, meta: SequenceMeta | dict) -> None:
        if isinstance(meta, dict):
            meta = SequenceMeta.model_validate(meta)
        write_json_atomic(self.path / "sequence.json", meta.model_dump(mode="json", exclude_none=True))

    def write_input(self, index: int, channels: dict[str, Any]) -> Path:
        path = self.path / "input" / frame_name(index)
        write_exr(path, {n: _as_array(t) for n, t in channels.items()}, compression=self.compression)
        return path

    def write_reference(self, index: int, channels: dict[str, Any]) -> Path:
        bad = [n for n in channels if n not in REFERENCE_CHANNELS]
        if bad:
            raise ValueError(f"reference frames hold only {REFERENCE_CHANNELS}, got {bad}")
        path = self.path / "reference" / frame_name(index)
        write_exr(path, {n: _as_array(t) for n, t in channels.items()}, compression=self.compression)
        return path

    def is_complete(self, index: int, input_channels: Iterable[str], size: tuple[int, int],
                    reference_size: tuple[int, int] | None = None) -> bool:
        """True when frame ``index`` is on disk whole (header readable, channels present, right size)."""
        try:
            files = [(self.path / "input" / frame_name(index), input_channels, size)]
            if reference_size is not None:
                files.append((self.path / "reference" / frame_name(index), ("color",), reference_size))
            for p, chans, sz in files:
                got_size, present = exr_info(p)
                if got_size != tuple(sz) or any(e not in present for c in chans for e in spec(c).exr_names):
                    return False
            return True
        except (OSError, ValueError):
            return False

    def clean_temp_files(self) -> int:
        n = 0
        for p in self.path.rglob("*.tmp*"):
            p.unlink()
            n += 1
        return n
