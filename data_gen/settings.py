"""What to render, as plain data (no Mitsuba import): tracer parameters, per-sequence settings, the job list."""

from __future__ import annotations

from dataclasses import dataclass, field

from rtdenoise.channels import RENDERED_CHANNELS


@dataclass(frozen=True)
class TracerParams:
    max_depth: int = 6  # as Mitsuba's path: 1 = emitters only, 2 = direct light, ...
    rr_depth: int = 5  # Russian roulette starts at this path depth (Mitsuba's default)


@dataclass(frozen=True)
class RenderSettings:
    frames: int
    output_size: tuple[int, int]
    scale: float = 1.0
    spp: int = 1
    reference_spp: int = 256  # 0: no references
    reference_split: bool = False  # also write reference diffuse/specular
    reshade: bool = False
    seed: int = 0
    tracer: TracerParams = field(default_factory=TracerParams)
    gradient_samples: bool = False  # A-SVGF's forward-projected gradient samples (data_gen/gradient_samples.py)

    @property
    def input_size(self) -> tuple[int, int]:
        """output_size / scale per axis, rounded to the nearest pixel."""
        return tuple(max(1, int(round(o / self.scale))) for o in self.output_size)

    @property
    def channels(self) -> list[str]:
        return (list(RENDERED_CHANNELS) + (["reshade"] if self.reshade else [])
                + (["gradient_samples"] if self.gradient_samples else []))

    def frame_seed(self, t: int) -> int:
        return self.seed * 10000 + t


@dataclass
class SequenceJob:
    """One sequence to render: its name, scene source and settings, plus the free-form scene description."""

    name: str
    source: object
    settings: RenderSettings
    description: dict = field(default_factory=dict)
