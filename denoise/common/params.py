"""One parameters object per method, NRD-style: every tunable is one field with its range, default and source.

A *knob* is a continuous parameter, stored as a 0-dim tensor so a loss can reach it (the runner turns knobs into
``nn.Parameter``s). A *setting* is discrete (level counts, switches) and stays a Python value. Both carry
``metadata`` = {range, doc, source}; :meth:`ParamsBase.describe` prints the table used in docs/DENOISERS.md.
Params files (YAML, written by the tuning stage) hold ``{method: NAME, params: {field: value}}``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import field, fields
from pathlib import Path
from typing import Any

import torch
import yaml

from rtdenoise.errors import ConfigError


def knob(default: float, lo: float, hi: float, doc: str, source: str):
    """A continuous, tunable parameter (0-dim float tensor) in [lo, hi]."""
    return field(default_factory=lambda: torch.tensor(float(default)),
                 metadata={"knob": True, "range": (lo, hi), "doc": doc, "source": source, "default": default})


def setting(default: Any, doc: str, source: str, range: tuple | None = None):
    """A discrete parameter (int / bool / float that is not tuned by gradient)."""
    return field(default=default, metadata={"knob": False, "range": range, "doc": doc, "source": source,
                                            "default": default})


# The remodulation settings every temporal filter has (read by denoise/common/modulation.py): one definition, a
# fresh dataclass field per class.

def factors_at_output_setting():
    return setting(True, "upscaling: accumulate the supersampled factors at output size (TAAU-style: this frame's "
                   "3x3 samples by distance) and remodulate there; false: at input size, then the bicubic upsample "
                   "of the colour", "this project (denoise/common/modulation.py)")


def factor_history_bicubic_setting():
    return setting(True, "the supersampled factors' history (albedo, emission, the background seen) is read bicubically "
                   "at its reprojected position (false: bilinearly, which blurs it every frame and cuts a small "
                   "emitter's light at its box)", "this project, as UE4 TAA reads its history (Catmull-Rom); "
                   "docs/DENOISERS.md 'Supersampled remodulation factors'")


def emission_minmax_box_setting():
    return setting(True, "the supersampled emission's history is clamped to the 3x3 min/max of this frame's "
                   "emission (false: the albedo's mean +- factor_box_sigma box, which clamps a small bright emitter "
                   "down)", "this project (docs/DENOISERS.md 'Emission history of small and moving emitters')")


def emission_surface_motion_setting():
    return setting(2.0, "pixels moving this far (input px) or more read their emission history per surface (object "
                   "id and depth tested taps) instead of bilinearly across edges (1e9: never)",
                   "this project (docs/DENOISERS.md 'Emission history of small and moving emitters')", (0.0, 1e9))


def emission_sample_hold_setting():
    return setting(True, "upscaling (factors at output size): each output pixel holds the emission of the last "
                   "sample inside it, its history read with the motion of the nearest bright emitter and clamped "
                   "to this frame's 3x3 min/max (false: blended and clamped as the albedo, which loses an emitter "
                   "smaller than an input pixel)",
                   "this project (docs/DENOISERS.md 'Emission of sub-pixel emitters at 2x')")


def emission_hold_clamp_setting():
    return setting(True, "with emission_sample_hold: an output pixel with no sample inside it this frame clamps its "
                   "held emission to the 3x3 min/max of this frame's emission (false: keeps it until a sample lands "
                   "inside; an emitter smaller than an input pixel keeps its energy, a switched-off or moved one "
                   "lingers until then)", "this project (docs/DENOISERS.md 'Emission of sub-pixel emitters at 2x')")


def factor_energy_radius_setting():
    return setting(32, "upscaling (factors at output size): the illumination times the accumulated factors is "
                   "rescaled so that its luminance over every (2r + 1)^2 window of output surface pixels equals the "
                   "illumination times this frame's factors (ratio clamped to [0.8, 1.25]; 0: off)",
                   "this project (docs/DENOISERS.md 'Energy of the factors at output size')", (0, 256))


def factor_presence_setting(default: bool = True):
    return setting(default, "the supersampled factors of a lobe accumulate only the samples where the surface has "
                   "that lobe (a surface that reflects through another lobe only, as a mirror's or a metal's "
                   "diffuse lobe or a matte surface's specular one, adds nothing to it); the illumination already "
                   "carries how much of the pixel those cover (false: every sample, so the rim of a mirror counts "
                   "that cover twice and goes dark)",
                   "this project (docs/DENOISERS.md 'Factors of absent lobes')")


def emission_restart_setting():
    return setting(True, "upscaling (factors at output size): where the emission's 3x3 sum over output pixels "
                   "changed against its history (abs(now - history) / max of both, above 0.65, rescaled to [0, 1]: the "
                   "emission's own temporal gradient), its history is replaced by this frame's reconstruction by "
                   "that much (a lamp that switches on or off is there at once instead of fading over ~10 frames)",
                   "this project (docs/DENOISERS.md 'A lamp that switches on at 2x')")


# the firefly clamp (denoise/common/firefly.py), measured on val 1x (docs/DENOISERS.md "Firefly clamp"): the
# temporal filters' ratio with their history's bound, the spatial-only bilateral's a tighter one (it gains from it)
FIREFLY_RATIO_TEMPORAL = 2.5
FIREFLY_RATIO_SPATIAL = 1.5
FIREFLY_SIGMA = 5.0
FIREFLY_KEEP_WINDOW = 16.0


def firefly_ratio_knob(default: float = FIREFLY_RATIO_TEMPORAL):
    """The input firefly clamp every classical method runs before its history (denoise/common/firefly.py)."""
    return knob(default, 1.0, 1e6, "firefly clamp: a surface pixel's input luminance is limited to this x the declared "
                "samples per pixel x the third brightest of its 24 neighbours (5x5), before any history or blur "
                "(1e6: off)",
                "this project (docs/DENOISERS.md 'Firefly clamp')")


def firefly_keep_window_setting():
    """Every classical method's firefly clamp keeps the excess of a sample clipped by at most this factor."""
    return setting(FIREFLY_KEEP_WINDOW, "a sample the firefly clamp cuts by at most this x its bound keeps the "
                   "excess, spread over the surface pixels of its 7x7 box (the frame keeps a caustic's light); above "
                   "it the excess is dropped (a firefly); 0: every excess dropped",
                   "this project (docs/DENOISERS.md 'Firefly clamp')", (0.0, 1e6))


def firefly_sigma_knob():
    """The temporal filters' firefly clamp also keeps a sample its own reprojected history makes plausible."""
    return knob(FIREFLY_SIGMA, 0.0, 1e6, "the firefly clamp keeps a sample up to its reprojected history's luminance "
                "mean + this x std where that is higher than the neighbourhood's bound (1e6: no clamp where there "
                "is history)", "this project (docs/DENOISERS.md 'Firefly clamp')")


class ParamsError(ConfigError):
    """A params file or override names an unknown parameter or a value outside its range."""


class ParamsBase:
    """Mixin for the per-method params dataclasses."""

    METHOD = ""

    @classmethod
    def knob_names(cls) -> list[str]:
        return [f.name for f in fields(cls) if f.metadata.get("knob")]

    @classmethod
    def setting_names(cls) -> list[str]:
        return [f.name for f in fields(cls) if not f.metadata.get("knob")]

    def to_dict(self) -> dict[str, Any]:
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = float(f"{float(v.detach()):.7g}") if isinstance(v, torch.Tensor) else v
        return out

    @classmethod
    def from_dict(cls, values: dict[str, Any], where: str = "params") -> "ParamsBase":
        known = {f.name: f for f in fields(cls)}
        unknown = [k for k in values if k not in known]
        if unknown:
            raise ParamsError(f"{where}: unknown {cls.METHOD} parameters {unknown}; known: {list(known)}")
        kw = {}
        for k, v in values.items():
            f = known[k]
            rng = f.metadata.get("range")
            if f.metadata.get("knob"):
                v = float(v)
                if rng is not None and not rng[0] <= v <= rng[1]:
                    raise ParamsError(f"{where}: {cls.METHOD}.{k} = {v} is outside its range {list(rng)}")
                kw[k] = torch.tensor(v)
            else:
                typ = type(f.default)
                if typ is bool and not isinstance(v, bool):
                    raise ParamsError(f"{where}: {cls.METHOD}.{k} must be true/false, got {v!r}")
                v = typ(v)
                if rng is not None and not rng[0] <= v <= rng[1]:
                    raise ParamsError(f"{where}: {cls.METHOD}.{k} = {v} is outside its range {list(rng)}")
                kw[k] = v
        return cls(**kw)

    def save_yaml(self, path: str | Path) -> None:
        Path(path).write_text(yaml.safe_dump({"method": self.METHOD, "params": self.to_dict()}, sort_keys=False))

    @classmethod
    def load_yaml(cls, path: str | Path) -> "ParamsBase":
        raw = yaml.safe_load(Path(path).read_text()) or {}
        if not isinstance(raw, dict):
            raise ParamsError(f"{path}: expected a mapping {{method: ..., params: {{...}}}}")
        method = raw.get("method", cls.METHOD)
        if method != cls.METHOD:
            raise ParamsError(f"{path}: holds parameters of {method!r}, not {cls.METHOD!r}")
        return cls.from_dict(raw.get("params", {}) or {}, where=str(path))

    @classmethod
    def describe(cls) -> str:
        """Markdown table: name | default | range | meaning | source."""
        rows = ["| parameter | default | range | meaning | source |", "|---|---|---|---|---|"]
        for f in fields(cls):
            m = f.metadata
            rng = "" if m.get("range") is None else f"{m['range'][0]}..{m['range'][1]}"
            rows.append(f"| `{f.name}` | {m['default']} | {rng} | {m['doc']} | {m['source']} |")
        return "\n".join(rows)

    def replace(self, **kw) -> "ParamsBase":
        return dataclasses.replace(self, **kw)


def value(x) -> float:
    """Python float of a knob (for the few places where a tensor knob sets a shape or a loop count)."""
    return float(x.detach()) if isinstance(x, torch.Tensor) else float(x)
