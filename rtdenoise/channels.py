"""The channel registry of format v1: one name for one buffer everywhere (EXR, Frame, configs, docs).

Each channel is stored in EXR as ``<name>.<component>`` (``color.R``, ``normal.X``, ``depth.Z``...).
See docs/FORMAT.md for units and conventions.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ChannelSpec:
    name: str
    components: tuple[str, ...]
    doc: str
    gbuffer: bool  # G-buffers must be finite; radiance channels may carry NaN/Inf from a renderer
    optional: bool = False  # may be absent from a valid sequence (methods run without it)

    @property
    def exr_names(self) -> tuple[str, ...]:
        return tuple(f"{self.name}.{c}" for c in self.components)

    @property
    def size(self) -> int:
        return len(self.components)


RGB = ("R", "G", "B")
XYZ = ("X", "Y", "Z")

_SPECS = [
    ChannelSpec("color", RGB, "noisy radiance (linear, HDR)", gbuffer=False),
    ChannelSpec("albedo", RGB, "diffuse albedo at the primary hit", gbuffer=True),
    ChannelSpec("specular_albedo", RGB, "directional albedo of the specular lobe", gbuffer=True, optional=True),
    ChannelSpec("normal", XYZ, "world-space unit shading normal (0 on background)", gbuffer=True),
    ChannelSpec("depth", ("Z",), "view-space distance along the camera's forward axis (0 on background)", gbuffer=True),
    ChannelSpec("position", XYZ, "world-space position of the primary hit (0 on background)", gbuffer=True),
    ChannelSpec("motion", ("X", "Y"), "previous unjittered projection minus current unjittered projection, input pixels", gbuffer=True),
    ChannelSpec("roughness", ("Y",), "linear (perceptual) roughness; GGX alpha = roughness^2", gbuffer=True, optional=True),
    ChannelSpec("emission", RGB, "emitted radiance seen at the primary hit", gbuffer=False),
    ChannelSpec("diffuse", RGB, "radiance whose first bounce sampled a diffuse lobe", gbuffer=False),
    ChannelSpec("specular", RGB, "radiance whose first bounce sampled a glossy/delta lobe", gbuffer=False),
    ChannelSpec("diffuse_hitdist", ("Y",), "primary hit to next hit along the diffuse path (0 = none)", gbuffer=True, optional=True),
    ChannelSpec("specular_hitdist", ("Y",), "primary hit to next hit along the specular path (0 = none)", gbuffer=True, optional=True),
    ChannelSpec("object_id", ("Y",), "integer shape id stored as float (0 = background)", gbuffer=True),
    ChannelSpec("reshade", RGB, "previous frame's rays shaded with the current scene state (A-SVGF gradients)", gbuffer=False, optional=True),
    ChannelSpec("gradient_samples", ("new", "old", "valid"), "forward-projected previous samples re-shaded now: "
                "luminance now and before, 1 at the landing pixel (A-SVGF gradients)", gbuffer=False, optional=True),
]

CHANNELS: dict[str, ChannelSpec] = {s.name: s for s in _SPECS}
INPUT_CHANNELS: tuple[str, ...] = tuple(CHANNELS)
REQUIRED_INPUT_CHANNELS: tuple[str, ...] = tuple(s.name for s in _SPECS if not s.optional)
# what data_gen's Mitsuba renders always write: every channel but the A-SVGF gradient inputs (requested per config).
# Renderers without material or path data (Cycles: docs/DATA.md) leave out the optional G-buffers among them.
RENDERED_CHANNELS: tuple[str, ...] = tuple(s.name for s in _SPECS if s.name not in ("reshade", "gradient_samples"))
REFERENCE_CHANNELS: tuple[str, ...] = ("color", "diffuse", "specular")


def spec(name: str) -> ChannelSpec:
    try:
        return CHANNELS[name]
    except KeyError:
        raise KeyError(f"unknown channel {name!r}; format v1 channels are {', '.join(CHANNELS)}") from None
