"""The render config (YAML): a list of sequences, each one scene family (or a user XML scene) with its settings.

    defaults:            # merged under every sequence (a sequence's own keys win)
      output_size: [64, 64]
      frames: 4
    sequences:
      - {name: smoke_x1, family: smoke, scale: 1}
      - {name: smoke_x2, family: smoke, scale: 2}

Unknown keys are errors that name the key (pydantic extra="forbid").
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from rtdenoise.config import Strict, read_yaml, validate_config
from rtdenoise.errors import ConfigError
from rtdenoise.sequence import SCALES

from .animation import CameraPath
from .settings import RenderSettings, SequenceJob, TracerParams
from .scenes import FAMILIES, XmlScene, make_scene


class CameraConfig(Strict):
    """A camera path (see data_gen/animation.py): static, orbit, dolly or pan, plus optional hand-held shake; or,
    for an XML scene, ``from_scene: true``: the file's own sensor, moved by ``orbit`` and ``dolly`` (SensorPath)."""

    path: Literal["static", "orbit", "dolly", "pan"] = "static"
    origin: tuple[float, float, float] = (0.0, 1.0, 4.0)
    target: tuple[float, float, float] = (0.0, 1.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fov_x: float = Field(45.0, gt=0, lt=180, description="horizontal field of view, degrees")
    speed: float = Field(0.0, description="orbit/pan: degrees per frame; dolly: units per frame")
    shake: float = Field(0.0, ge=0, description="hand-held shake amplitude, degrees")
    shake_seed: int = 0
    from_scene: bool = Field(False, description="xml: start at the file's sensor (to_world, fov); origin/target/fov_x/path/speed/shake unused")
    orbit: float = Field(0.0, description="from_scene: degrees per frame about the up axis through the point the sensor looks at")
    dolly: float = Field(0.0, description="from_scene: fraction of the distance to that point per frame, towards it when > 0")

    @model_validator(mode="after")
    def _from_scene_alone(self):
        own = {"path", "origin", "target", "fov_x", "speed", "shake", "shake_seed"} & self.model_fields_set
        if self.from_scene and own:
            raise ValueError(f"from_scene takes the sensor's view; {sorted(own)} cannot be set with it")
        moves = {"orbit", "dolly"} & self.model_fields_set
        if not self.from_scene and moves:
            raise ValueError(f"{sorted(moves)} need from_scene: true (the other paths use path/speed)")
        return self

    def build(self) -> CameraPath:
        return CameraPath(self.path, self.origin, self.target, self.up, self.fov_x, self.speed, self.shake, self.shake_seed)


class SequenceConfig(Strict):
    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="folder name under --out")
    family: Literal[tuple(FAMILIES) + ("xml",)] = Field(description="scene family, or xml with scene_file")  # type: ignore[valid-type]
    scene_file: str | None = Field(None, description="Mitsuba XML scene (family: xml)")
    seed: int = Field(0, ge=0, le=400_000, description="scene randomisation and sampler seeds (frame seed = seed * 10000 + t)")
    params: dict[str, Any] = Field(default_factory=dict, description="family parameters (see data_gen/scenes.py)")
    camera: CameraConfig | None = Field(None, description="replaces the family's camera path (required for xml)")
    frames: int = Field(ge=1)
    output_size: tuple[int, int] = Field(description="[W, H] of the references")
    scale: float = Field(1.0, description="output / input per axis, one of 1, 1.3, 1.5, 1.7, 2, 3")
    spp: int = Field(1, ge=1, description="paths per input pixel, all through pixel centre + jitter")
    reference_spp: int = Field(256, ge=0, description="paths per reference pixel over the pixel's box; 0 = none")
    reference_split: bool = Field(False, description="also write reference diffuse/specular")
    reshade: bool = Field(False, description="write reshade (A-SVGF temporal gradients); costs one more noisy pass")
    gradient_samples: bool = Field(False, description="write gradient_samples (A-SVGF's forward-projected gradient "
                                   "samples: 1/9 of the pixels re-shaded); needs the llvm variant")
    max_depth: int = Field(6, ge=1, description="path vertices, as Mitsuba's path: 2 = direct light only")
    rr_depth: int = Field(5, ge=1, description="Russian roulette from this depth on")

    @field_validator("scale")
    @classmethod
    def _known_scale(cls, v):
        if v not in SCALES:
            raise ValueError(f"scale {v} is not one of {list(SCALES)}")
        return v

    @field_validator("output_size")
    @classmethod
    def _positive(cls, v):
        if min(v) < 1:
            raise ValueError("output_size must be positive")
        return v

    @model_validator(mode="after")
    def _xml_needs_file_and_camera(self):
        if self.family == "xml" and self.scene_file is not None and not Path(self.scene_file).is_file():
            raise ValueError(f"scene_file {self.scene_file}: no such file")
        if self.family == "xml" and (self.scene_file is None or self.camera is None):
            raise ValueError("family xml needs scene_file and camera")
        if self.camera is not None and self.camera.from_scene and self.family != "xml":
            raise ValueError("camera from_scene needs family xml (a file with a sensor)")
        return self

    def settings(self) -> RenderSettings:
        return RenderSettings(self.frames, tuple(self.output_size), self.scale, self.spp, self.reference_spp,
                              self.reference_split, self.reshade, self.seed, TracerParams(self.max_depth, self.rr_depth),
                              self.gradient_samples)

    def job(self) -> SequenceJob:
        cam = self.camera.build() if self.camera is not None and not self.camera.from_scene else None
        if self.family == "xml":
            try:
                source = XmlScene(self.scene_file, cam)
            except RuntimeError as e:  # Mitsuba's parser: the file, the line and what it could not read
                first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
                raise ConfigError(f"sequence {self.name!r}: scene_file {self.scene_file}: Mitsuba cannot load it "
                                  f"({first})") from None
            if self.camera.from_scene:
                w, h = self.output_size
                source.camera = source.sensor_path(w / h, self.camera.orbit, self.camera.dolly, self.camera.up)
        else:
            try:
                source = make_scene(self.family, self.seed, self.params, cam)
            except KeyError as e:
                raise ConfigError(f"sequence {self.name!r}: params: {e.args[0]}") from None
        config = self.model_dump(mode="json", exclude_none=True)
        if not self.gradient_samples:
            # off, the record is what it was before the key existed: those folders resume instead of being refused
            config.pop("gradient_samples")
        desc = {**source.describe(), "seed": self.seed, "config": config}
        return SequenceJob(self.name, source, self.settings(), desc)


class RenderConfig(Strict):
    defaults: dict[str, Any] = Field(default_factory=dict, description="keys merged under every sequence")
    sequences: list[SequenceConfig]

    @model_validator(mode="before")
    @classmethod
    def _merge_defaults(cls, raw):
        if isinstance(raw, dict) and isinstance(raw.get("sequences"), list):
            d = raw.get("defaults") or {}
            raw = {**raw, "sequences": [{**d, **s} if isinstance(s, dict) else s for s in raw["sequences"]]}
        return raw

    @model_validator(mode="after")
    def _unique_names(self):
        names = [s.name for s in self.sequences]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"sequence names must be unique: {dup}")
        return self


def load_config(path: str | Path, scene_file: str | None = None) -> RenderConfig:
    """Read a render config; ``scene_file`` (from --scene) turns every sequence into that XML scene."""
    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping with 'sequences'")
    if scene_file is not None and not Path(scene_file).is_file():
        raise ConfigError(f"--scene {scene_file}: no such file")
    if scene_file is not None:
        for s in raw.get("sequences", []):
            if isinstance(s, dict):
                s["family"], s["scene_file"] = "xml", str(scene_file)
                s.pop("params", None)

    def with_name(loc: list) -> list:  # sequences.3 -> sequences.3(glossy_x1)
        if len(loc) >= 2 and loc[0] == "sequences" and isinstance(loc[1], int):
            seqs = raw.get("sequences", [])
            name = seqs[loc[1]].get("name") if loc[1] < len(seqs) and isinstance(seqs[loc[1]], dict) else None
            loc[1] = f"{loc[1]}({name})" if name else loc[1]
        return loc

    return validate_config(raw, RenderConfig, path, with_name)
