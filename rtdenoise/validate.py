"""``rtdenoise validate SEQ``: every check of format v1 on a sequence folder, with a summary.

Errors (exit 1): unreadable/unknown-version metadata, missing frames, missing channels, wrong sizes, wrong
pixel types, truncated files, NaN/Inf in a G-buffer, normals not unit length on hit pixels, depth <= 0 on a hit,
non-zero G-buffers on background pixels, frame 0 with motion, ``gradient_samples`` that are not one sample per 3x3
stratum (valid not 0/1, values where none landed, negative luminances, more than one per stratum, any on frame 0), depth that is not the view-space z of position,
positions that do not project onto pixel_centre + jitter, colour != diffuse + specular + emission, frame files
beyond the ``frames`` that sequence.json lists (left by another render).
Warnings: NaN/Inf in radiance channels (renderers produce them; denoisers must cope).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from .camera import pixel_centres, project, world_to_camera
from .errors import FormatError
from .sequence import Sequence

# Tolerances (px / relative); loose enough for float16 storage, tight enough to catch a convention error
# (a sign flip or a missing jitter moves points by >= 0.25 px).
PROJECTION_TOL_PX = 0.05
NORMAL_TOL = 1e-2
DEPTH_REL_TOL = 2e-3
MOTION0_TOL_PX = 1e-3
SPLIT_REL_TOL = 1e-3


@dataclass
class Report:
    path: Path
    problems: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    stats: dict[str, float] = field(default_factory=dict)
    frames_checked: int = 0

    @property
    def ok(self) -> bool:
        return not self.problems

    def summary(self) -> str:
        lines = [f"{self.path}: {'OK' if self.ok else 'FAILED'} ({self.frames_checked} frames checked)"]
        lines += [f"  {k}: {v:.4g}" for k, v in self.stats.items()]
        lines += [f"  warning: {w}" for w in self.warnings]
        lines += [f"  error: {p}" for p in self.problems]
        return "\n".join(lines)


def _max_stat(report: Report, key: str, value: float) -> None:
    report.stats[key] = max(report.stats.get(key, 0.0), float(value))


GRADIENT_STRATUM = 3  # gradient_samples: at most one per 3x3 stratum of the frame


def _check_gradient_samples(g: torch.Tensor, path, i: int, report: Report) -> None:
    """format v1's ``gradient_samples`` (1, 3, H, W) = (new, old, valid): docs/FORMAT.md."""
    new_old, valid = g[:, :2], g[:, 2:3]
    if not torch.isin(valid, torch.tensor([0.0, 1.0], dtype=valid.dtype)).all():
        report.problems.append(f"{path}: channel 'gradient_samples' valid is not 0 or 1 everywhere")
        return
    if (new_old * (1 - valid)).abs().amax().item() > 0:
        report.problems.append(f"{path}: channel 'gradient_samples' has new/old values where no sample landed (valid 0)")
    if (new_old < 0).any():
        report.problems.append(f"{path}: channel 'gradient_samples' has negative luminances")
    h, w = valid.shape[-2:]
    per_stratum = F.avg_pool2d(valid.float(), GRADIENT_STRATUM, ceil_mode=True, divisor_override=1)
    if per_stratum.amax().item() > 1:
        report.problems.append(f"{path}: channel 'gradient_samples' has {int((per_stratum > 1).sum())} 3x3 strata "
                               f"with more than one sample; expected at most one per stratum")
    if i == 0 and valid.any():
        report.problems.append(f"{path}: frame 0 has gradient samples; expected none (no previous frame)")


def _check_frame(seq: Sequence, i: int, report: Report) -> None:
    path = seq.input_path(i)
    f = seq.frame(i, finite_gbuffers=True)  # raises on missing/size/dtype/truncated/NaN G-buffers
    for name in ("color", "diffuse", "specular", "emission", "reshade", "gradient_samples"):
        t = getattr(f, name)
        if t is not None and not torch.isfinite(t).all():
            report.warnings.append(f"{path}: {int((~torch.isfinite(t)).sum())} NaN/Inf values in radiance channel {name!r}")
    if f.gradient_samples is not None:
        _check_gradient_samples(f.gradient_samples.nan_to_num(0.0), path, i, report)
    n_len = f.normal.norm(dim=1, keepdim=True)
    hit = n_len > 0.5
    bg = ~hit
    if hit.any():
        err = (n_len[hit] - 1).abs().max().item()
        _max_stat(report, "max | |normal| - 1 | on hits", err)
        if err > NORMAL_TOL:
            report.problems.append(f"{path}: channel 'normal' not unit length on hit pixels (max error {err:.3g}, tolerance {NORMAL_TOL})")
        if (f.depth[hit] <= 0).any():
            report.problems.append(f"{path}: channel 'depth' <= 0 on {int((f.depth[hit] <= 0).sum())} hit pixels; expected > 0")
    if bg.any():
        bad = [n for n in ("depth", "position") if (getattr(f, n).abs() * bg).amax().item() > 0]
        if (n_len[bg] > 0).any():
            bad.append("normal")
        if bad:
            report.problems.append(f"{path}: background pixels (no hit) must have 0 in {bad}")
    if i == 0:
        m = f.motion.abs().max().item()
        _max_stat(report, "max |motion| on frame 0 (px)", m)
        if m > MOTION0_TOL_PX:
            report.problems.append(f"{path}: frame 0 has motion up to {m:.3g} px; expected 0")
    if hit.any():
        cam = f.camera
        pos = f.position.double()
        pix, _ = project(pos, cam.to_world, cam.fov_x, seq.meta.input_size)
        target = pixel_centres(seq.meta.input_size, f.jitter, dtype=torch.float64)
        d = (pix - target).norm(dim=1, keepdim=True)[hit]
        med = d.median().item()
        _max_stat(report, "median projection error (px)", med)
        if med > PROJECTION_TOL_PX:
            report.problems.append(
                f"{path}: 'position' projected with the frame's camera lands {med:.3g} px (median) from pixel_centre + jitter; "
                f"expected < {PROJECTION_TOL_PX} (camera convention or jitter sign?)"
            )
        z = world_to_camera(pos, cam.to_world)[:, 2:3]
        rel = ((z - f.depth.double()).abs() / z.abs().clamp_min(1e-6))[hit].median().item()
        _max_stat(report, "median |depth - view z| / z", rel)
        if rel > DEPTH_REL_TOL:
            report.problems.append(f"{path}: 'depth' is not the view-space z of 'position' (median relative error {rel:.3g})")
    if all(getattr(f, n) is not None for n in ("diffuse", "specular", "emission")):
        s = f.diffuse.double() + f.specular.double() + f.emission.double()
        c = f.color.double()
        ok = torch.isfinite(s) & torch.isfinite(c)
        rel = ((s - c).abs() / (c.abs() + 1e-3))[ok].max().item() if ok.any() else 0.0
        _max_stat(report, "max |color - (diffuse+specular+emission)| rel", rel)
        if rel > SPLIT_REL_TOL:
            report.problems.append(f"{path}: color != diffuse + specular + emission (max relative error {rel:.3g})")


def validate_sequence(path: str | Path, check_references: bool = True) -> Report:
    """Run every format-v1 check on a sequence folder; never raises on bad data, returns a Report."""
    report = Report(Path(path))
    try:
        seq = Sequence(path)
    except FormatError as e:
        report.problems.append(str(e))
        return report
    for sub in ("input", "reference"):
        extra = sorted(p.name for p in (seq.path / sub).glob("*.exr")
                       if not (p.stem.isdigit() and len(p.stem) == 4 and int(p.stem) < len(seq)))
        if extra:
            report.problems.append(f"{seq.path / sub}: {len(extra)} files beyond the {len(seq)} frames sequence.json "
                                   f"lists ({', '.join(extra[:4])}{', ...' if len(extra) > 4 else ''}): left by "
                                   f"another render?")
    for i in range(len(seq)):
        try:
            _check_frame(seq, i, report)
            if check_references and seq.meta.reference_spp > 0:
                ref = seq.reference(i)
                if not torch.isfinite(ref.color).all():
                    report.problems.append(f"{seq.reference_path(i)}: reference 'color' holds NaN/Inf")
            report.frames_checked += 1
        except (FormatError, FileNotFoundError) as e:
            report.problems.append(str(e))
    return report


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("sequences", nargs="+", type=Path, help="sequence folder(s) holding sequence.json")
    p.add_argument("--no-references", action="store_true", help="skip reading reference/ frames")


def run(args: argparse.Namespace) -> int:
    ok = True
    for s in args.sequences:
        rep = validate_sequence(s, check_references=not args.no_references)
        print(rep.summary())
        ok &= rep.ok
    return 0 if ok else 1
