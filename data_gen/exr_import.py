"""``rtdenoise import EXR_DIR --cameras cameras.json --out SEQ``: Cycles multilayer EXRs + a camera file -> format v1.

A renderer's passes become format-v1 channels by the table :data:`SOURCES` (Cycles' pass names first, then the
names other renderers use for the same buffer); :func:`channels_of_passes` does the conversion of one frame and is
what ``rtdenoise render-blender`` runs on its own Cycles renders, so both routes make the same sequence.

Conventions (measured on Cycles 5.0 renders; tests/test_blender.py checks each against the camera matrices):
- ``Denoising Normal`` is in camera space with +x right, +y up, +z forward: world = to_world (-x, y, z) (to_world in
  Mitsuba's convention, +x left). ``Normal`` (world space) fills pixels where it is 0 (a hit seen through a
  smooth mirror, whose denoising features are the reflected surface's, with none behind it).
- ``Vector``'s first two components are the previous minus the current raster position in pixels, y up:
  format motion = (V.x, -V.y). Cycles projects the point's previous position (object and camera transforms of
  t-1) with frame t's projection, lens shift included, so a per-frame jitter cancels and the result is already
  the unjittered difference the format asks for (measured: adding jitter(t-1) - jitter(t) was off by exactly
  that). Cycles writes 0 on background pixels; there the motion is the ray direction's, from the camera alone.
- ``Depth`` is 1e10 on background (the hit mask); ``depth`` is the view z of ``Position`` (equal to Cycles' Depth
  to 4e-8 relative, and exactly the format's definition).
- diffuse = (Diffuse Direct + Indirect) x Diffuse Color (+ Volume Direct + Indirect), specular = (Glossy Direct +
  Indirect) x Glossy Color + (Transmission Direct + Indirect) x Transmission Color, emission = Emission +
  Environment: their sum is Combined to 3e-7 relative.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rtdenoise.errors import FormatError, MetadataError, MissingChannelError, MissingFrameError
from rtdenoise.sequence import FORMAT_NAME, FORMAT_VERSION, SequenceMeta

from .blender_camera import CAMERA_FILE_FORMAT, CAMERA_FILE_VERSION

BACKGROUND_DEPTH = 1e9  # Cycles' Depth pass is 1e10 where the camera ray escapes
OFF_SCREEN_FACTOR = -2.0  # docs/FORMAT.md: motion with no previous projection is (-2 W, -2 H)

# format-v1 channel -> the pass names it is read from, first found wins: Cycles' names (what render-blender
# writes), then other renderers' names for the same buffer (docs/DATA.md's table). A tuple is a sum of products.
SOURCES: dict[str, list[tuple[str, object]]] = {
    "color": [("Combined", "Combined"), ("RGBA", "RGBA"), ("beauty", "beauty"), ("Beauty", "Beauty")],
    "albedo": [("Denoising Albedo", "Denoising Albedo"), ("albedo", "albedo")],
    "normal": [("Denoising Normal", "camera"), ("Normal", "world"), ("N", "world")],
    "position": [("Position", "Position"), ("P", "P")],
    "object_id": [("Object Index", "Object Index"), ("IndexOB", "IndexOB"), ("ID", "ID")],
    "motion": [("Vector", "cycles")],
    # not a channel: the hit mask (where the camera ray met a surface), from the depth pass
    "hit mask": [("Depth", "Depth"), ("Z", "Z")],
}
# the light passes: (sum of products of passes), each pass optional unless listed in REQUIRED_SPLIT
DIFFUSE_TERMS = [("Diffuse Direct", "Diffuse Color"), ("Diffuse Indirect", "Diffuse Color"), ("Volume Direct",),
                 ("Volume Indirect",)]
SPECULAR_TERMS = [("Glossy Direct", "Glossy Color"), ("Glossy Indirect", "Glossy Color"),
                  ("Transmission Direct", "Transmission Color"), ("Transmission Indirect", "Transmission Color")]
EMISSION_TERMS = [("Emission",), ("Environment",)]
SPLIT_ALIASES = {"diffuse": ["diffuse"], "specular": ["specular"], "emission": ["emission"]}  # Arnold's summed AOVs
REQUIRED_SPLIT = ("Diffuse Direct", "Diffuse Indirect", "Diffuse Color", "Glossy Direct", "Glossy Indirect",
                  "Glossy Color", "Emission")
# what Cycles has no pass for: absent from the sequence (docs/DATA.md)
ABSENT = ("specular_albedo", "roughness", "diffuse_hitdist", "specular_hitdist")
CHANNELS = ("color", "albedo", "normal", "depth", "position", "motion", "emission", "diffuse", "specular", "object_id")
COMPONENT_ORDER = ("R", "G", "B", "X", "Y", "Z", "W", "A", "V")


# ------------------------------------------------------------------------------------------------ reading
def read_passes(path: Path, layer: str | None = None) -> tuple[dict[str, np.ndarray], tuple[int, int]]:
    """Every pass of a (multilayer, multi-part) EXR as {pass name: (C, H, W) float64}, the view layer prefix
    removed (``ViewLayer.Denoising Normal.X`` -> ``Denoising Normal``); components in R G B / X Y Z (W) order."""
    import OpenEXR

    try:
        f = OpenEXR.File(str(path), separate_channels=True)
    except Exception as e:  # OpenEXR raises plain exceptions on truncated files
        raise FormatError(f"{path}: not a readable EXR file ({e})") from None
    comps: dict[str, dict[str, np.ndarray]] = {}
    layers = set()
    size = None
    for part in f.parts:
        for name, ch in part.channels.items():
            tokens = name.split(".")
            lay, pas, comp = (".".join(tokens[:-2]), tokens[-2], tokens[-1]) if len(tokens) >= 3 else (
                "", tokens[0] if len(tokens) == 2 else "", tokens[-1])
            if layer is not None and lay != layer:
                continue
            layers.add(lay)
            px = np.asarray(ch.pixels, dtype=np.float64)
            size = (px.shape[1], px.shape[0])
            comps.setdefault(pas, {})[comp] = px
    if len(layers) > 1:
        raise FormatError(f"{path}: holds view layers {sorted(layers)}; choose one with --layer")
    if size is None:
        raise MissingChannelError(f"{path}: no channels" + (f" in view layer {layer!r}" if layer else ""))
    passes = {}
    for pas, cs in comps.items():
        order = sorted(cs, key=lambda c: COMPONENT_ORDER.index(c) if c in COMPONENT_ORDER else 99)
        passes[pas or "Combined"] = np.stack([cs[c] for c in order])
    return passes, size


def _first(passes: dict, channel: str, path: Path):
    for name, kind in SOURCES[channel]:
        if name in passes:
            return name, kind, passes[name]
    raise MissingChannelError(f"{path}: no pass for {channel!r}; expected one of "
                              f"{', '.join(repr(n) for n, _ in SOURCES[channel])} (docs/DATA.md)")


def _rgb(a: np.ndarray) -> np.ndarray:
    return a[:3] if a.shape[0] >= 3 else np.repeat(a[:1], 3, 0)


def _terms(passes: dict, terms, alias: list[str], channel: str, path: Path) -> tuple[np.ndarray, str]:
    for name in alias:
        if name in passes and not any(t[0] in passes for t in terms):
            return _rgb(passes[name]), name
    missing = [p for t in terms for p in t if p in REQUIRED_SPLIT and p not in passes]
    if missing:
        raise MissingChannelError(f"{path}: {channel!r} needs the passes {sorted(set(missing))} (Cycles: enable "
                                  f"them in View Layer > Passes; docs/DATA.md)")
    total, used = 0.0, []
    for t in terms:
        if all(p in passes for p in t):
            prod = 1.0
            for p in t:
                prod = prod * _rgb(passes[p])
            total = total + prod
            used.append(" x ".join(t))
    return np.asarray(total, dtype=np.float64), " + ".join(used)


# ------------------------------------------------------------------------------------------------ geometry
@dataclass
class Cam:
    to_world: np.ndarray  # (4, 4), Mitsuba convention
    fov_x: float
    jitter: tuple[float, float]

    @classmethod
    def of(cls, entry: dict) -> "Cam":
        return cls(np.asarray(entry["camera"]["to_world"], np.float64), float(entry["camera"]["fov_x"]),
                   tuple(entry["jitter"]))

    def to_camera(self, p: np.ndarray, direction: bool = False) -> np.ndarray:
        inv = np.linalg.inv(self.to_world)
        c = np.einsum("ij,jhw->ihw", inv[:3, :3], p)
        return c if direction else c + inv[:3, 3, None, None]

    def project(self, c: np.ndarray, size: tuple[int, int]) -> np.ndarray:
        """Camera-space points (3, H, W) -> unjittered pixel coordinates (2, H, W); docs/FORMAT.md."""
        w, h = size
        k = 1.0 / (2.0 * math.tan(math.radians(self.fov_x) / 2))
        z = np.where(c[2] > 1e-12, c[2], 1.0)
        return np.stack([(0.5 - c[0] / z * k) * w, (0.5 - c[1] / z * k * w / h) * h])

    def ray_directions(self, size: tuple[int, int]) -> np.ndarray:
        """World directions (3, H, W) of the primary rays through pixel_centre + jitter."""
        w, h = size
        k = 1.0 / (2.0 * math.tan(math.radians(self.fov_x) / 2))
        ys, xs = np.mgrid[0:h, 0:w].astype(np.float64) + 0.5
        u, v = (xs + self.jitter[0]) / w, (ys + self.jitter[1]) / h
        c = np.stack([-(u - 0.5) / k, -(v - 0.5) / k * h / w, np.ones_like(u)])
        return np.einsum("ij,jhw->ihw", self.to_world[:3, :3], c)


def pixel_grid(size: tuple[int, int], jitter) -> np.ndarray:
    w, h = size
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64) + 0.5
    return np.stack([xs + jitter[0], ys + jitter[1]])


def camera_motion(points: np.ndarray, hit: np.ndarray, cam: Cam, prev: Cam, size: tuple[int, int]) -> np.ndarray:
    """Motion from the cameras alone (static geometry; on misses the ray direction as a point at infinity), with
    (-2 W, -2 H) where the point is behind the previous camera."""
    dirs = cam.ray_directions(size)
    c_hit, c_dir = prev.to_camera(points), prev.to_camera(dirs, direction=True)
    c = np.where(hit[None], c_hit, c_dir)
    m = prev.project(c, size) - pixel_grid(size, cam.jitter)
    return behind(m, c[2], size)


def behind(motion: np.ndarray, z_prev: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    off = np.array([OFF_SCREEN_FACTOR * size[0], OFF_SCREEN_FACTOR * size[1]])[:, None, None]
    return np.where((z_prev <= 0)[None], off, motion)


def channels_of_passes(passes: dict, cam: Cam, prev: Cam | None, size: tuple[int, int], path: Path
                       ) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """One frame's format-v1 input channels (C, H, W) float32 from a renderer's passes, and the pass each came from.

    ``prev``: the previous frame's camera (None on the first frame: motion 0)."""
    src = {}
    name, _, color = _first(passes, "color", path)
    src["color"] = name
    name, _, zpass = _first(passes, "hit mask", path)
    hit = np.isfinite(zpass[0]) & (zpass[0] > 0) & (zpass[0] < BACKGROUND_DEPTH)
    src["hit mask"] = f"{name} < {BACKGROUND_DEPTH:g}"
    name, _, pos = _first(passes, "position", path)
    position = np.where(hit[None], pos[:3], 0.0)
    src["position"] = name
    depth = np.where(hit, cam.to_camera(position)[2], 0.0)[None]
    src["depth"] = f"view z of {name}"
    name, kind, n = _first(passes, "normal", path)
    n = n[:3]
    if kind == "camera":
        n = np.einsum("ij,jhw->ihw", cam.to_world[:3, :3], n * np.array([-1.0, 1.0, 1.0])[:, None, None])
    src["normal"] = name + (" (camera space -> world)" if kind == "camera" else "")
    length = np.linalg.norm(n, axis=0)
    if kind == "camera" and "Normal" in passes and (hit & (length < 1e-6)).any():
        fill = hit & (length < 1e-6)
        n = np.where(fill[None], passes["Normal"][:3], n)
        length = np.linalg.norm(n, axis=0)
        src["normal"] += "; Normal where it is 0"
    normal = np.where((hit & (length > 1e-12))[None], n / np.maximum(length, 1e-12), 0.0)
    name, _, alb = _first(passes, "albedo", path)
    albedo = np.where(hit[None], _rgb(alb), 0.0)
    src["albedo"] = name
    name, _, oid = _first(passes, "object_id", path)
    object_id = np.where(hit, np.round(oid[0]), 0.0)[None]
    src["object_id"] = name
    diffuse, src["diffuse"] = _terms(passes, DIFFUSE_TERMS, SPLIT_ALIASES["diffuse"], "diffuse", path)
    specular, src["specular"] = _terms(passes, SPECULAR_TERMS, SPLIT_ALIASES["specular"], "specular", path)
    emission, src["emission"] = _terms(passes, EMISSION_TERMS, SPLIT_ALIASES["emission"], "emission", path)
    if prev is None:
        motion = np.zeros((2, size[1], size[0]))
        src["motion"] = "0 (first frame)"
    else:
        moved = camera_motion(position, hit, cam, prev, size)
        if "Vector" in passes:
            v = passes["Vector"]
            vec = np.stack([v[0], -v[1]])  # no jitter term: both positions go through frame t's projection
            z_prev = prev.to_camera(position)[2]
            motion = np.where(hit[None], behind(vec, np.where(hit, z_prev, 1.0), size), moved)
            src["motion"] = "Vector (x, -y); misses: camera"
        else:
            motion = moved
            src["motion"] = "camera only (no Vector pass: static geometry)"
    out = {"color": _rgb(color), "albedo": albedo, "normal": normal, "depth": depth, "position": position,
           "motion": motion, "emission": emission, "diffuse": diffuse, "specular": specular, "object_id": object_id}
    return {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in out.items()}, src


# ------------------------------------------------------------------------------------------------ files
_FRAME_NUMBER = re.compile(r"(\d+)$")


def numbered_exrs(folder: Path) -> dict[int, Path]:
    """{frame number: file} of the EXRs in ``folder`` (the number is the stem's trailing digits, as Blender
    writes ``name0001.exr``)."""
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such folder of EXR files")
    files = {}
    for p in sorted(folder.glob("*.exr")):
        m = _FRAME_NUMBER.search(p.stem)
        if m is None:
            raise MissingFrameError(f"{p}: no frame number at the end of the name (expected e.g. frame0001.exr)")
        n = int(m.group(1))
        if n in files:
            raise MissingFrameError(f"{p}: frame {n} also in {files[n].name}")
        files[n] = p
    if not files:
        raise MissingFrameError(f"{folder}: no .exr files")
    return files


def read_camera_file(path: Path) -> dict:
    try:
        data = json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such camera file (write it with blender_camera.py, docs/DATA.md)") from None
    except json.JSONDecodeError as e:
        raise MetadataError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(data, dict) or data.get("format") != CAMERA_FILE_FORMAT or data.get("version") != CAMERA_FILE_VERSION:
        raise MetadataError(f"{path}: format/version is not {CAMERA_FILE_FORMAT!r} {CAMERA_FILE_VERSION}")
    for i, e in enumerate(data.get("frames", [])):
        for key in ("frame", "camera", "jitter", "time", "seed"):
            if key not in e:
                raise MetadataError(f"{path}: frames[{i}] has no {key!r}")
    if not data.get("frames"):
        raise MetadataError(f"{path}: frames: empty")
    return data


def parse_frames(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    m = re.fullmatch(r"(-?\d+)-(-?\d+)|(-?\d+)", text)
    if not m:
        raise argparse.ArgumentTypeError(f"--frames {text!r}: expected A-B (inclusive) or one number")
    a, b = (int(m.group(1)), int(m.group(2))) if m.group(1) is not None else (int(m.group(3)),) * 2
    if b < a:
        raise argparse.ArgumentTypeError(f"--frames {text!r}: the last frame is before the first")
    return a, b


@dataclass
class ImportResult:
    path: Path
    frames: int
    sources: dict


def import_sequence(exr_dir: Path, cameras: Path, out: Path, references: Path | None = None, spp: int | None = None,
                    reference_spp: int | None = None, frames: tuple[int, int] | None = None, layer: str | None = None,
                    contents: dict | None = None, scene: dict | None = None, overwrite: bool = False) -> ImportResult:
    """Convert a folder of renderer EXRs (+ optional references at output size) and a camera file into a format-v1
    sequence at ``out`` (built as ``out.partial``, renamed when complete).

    ``contents``: flags the caller knows to be true (render-blender reads ``moving_objects``/``changing_lights``
    from the scene's animation), OR'ed with what the frames show: ``specular``/``emission`` where those channels
    are non-zero, ``moving_camera`` where cameras differ, ``moving_objects`` where the Vector pass differs from the
    camera's motion by more than 0.05 px on a hit pixel (``changing_lights``: the caller's word only)."""
    from rtdenoise.atomic import StagedFolder
    from rtdenoise.sequence import SCALES, SequenceWriter

    staged = StagedFolder(out, overwrite, what="imported sequence")
    staged.check()
    cam_data = read_camera_file(cameras)
    inputs = numbered_exrs(Path(exr_dir))
    by_frame = {int(e["frame"]): e for e in cam_data["frames"]}
    numbers = sorted(inputs)
    if frames is not None:
        numbers = [n for n in numbers if frames[0] <= n <= frames[1]]
        if not numbers:
            raise MissingFrameError(f"{exr_dir}: no EXR with a frame number in {frames[0]}-{frames[1]}")
    if numbers != list(range(numbers[0], numbers[0] + len(numbers))):
        raise MissingFrameError(f"{exr_dir}: frames {numbers[0]}..{numbers[-1]} are not consecutive "
                                f"(have {numbers[:8]}{'...' if len(numbers) > 8 else ''})")
    no_camera = [n for n in numbers if n not in by_frame]
    if no_camera:
        raise MetadataError(f"{cameras}: no camera for frames {no_camera[:8]} (it lists {sorted(by_frame)[:8]}...)")
    refs = numbered_exrs(Path(references)) if references is not None else {}
    if references is not None:
        missing = [n for n in numbers if n not in refs]
        if missing:
            raise MissingFrameError(f"{references}: no reference EXR for frames {missing[:8]}")
        if reference_spp is None or reference_spp < 1:
            raise MetadataError("--reference-spp: give the samples per pixel of the references (>= 1)")
    spp = int(spp if spp is not None else cam_data.get("samples", 1))
    cams = [Cam.of(by_frame[n]) for n in numbers]
    flags = {"specular": False, "emission": False, "moving_objects": False}
    sources = {}
    with staged as work:
        writer = SequenceWriter(work)
        size = out_size = None
        for t, n in enumerate(numbers):
            passes, fsize = read_passes(inputs[n], layer)
            if size is None:
                size = fsize
            elif fsize != size:
                raise FormatError(f"{inputs[n]}: {fsize[0]}x{fsize[1]}, the first frame is {size[0]}x{size[1]}")
            prev = cams[t - 1] if t else None
            ch, src = channels_of_passes(passes, cams[t], prev, size, inputs[n])
            sources = src  # the last frame's (frame 0 has no motion source)
            hit = ch["depth"][0] > 0
            flags["specular"] |= bool((ch["specular"][:, hit] > 0).any())
            flags["emission"] |= bool((ch["emission"] > 0).any())
            if prev is not None and "Vector" in passes:
                still = camera_motion(ch["position"].astype(np.float64), hit, cams[t], prev, size)
                flags["moving_objects"] |= bool((np.abs(ch["motion"] - still).max(0)[hit] > 0.05).any())
            writer.write_input(t, ch)
            if refs:
                rpasses, rsize = read_passes(refs[n], layer)
                out_size = out_size or rsize
                if rsize != out_size:
                    raise FormatError(f"{refs[n]}: {rsize[0]}x{rsize[1]}, the first reference is {out_size[0]}x{out_size[1]}")
                writer.write_reference(t, {"color": np.ascontiguousarray(_rgb(_first(rpasses, "color", refs[n])[2]),
                                                                          dtype=np.float32)})
        out_size = out_size or size
        scale = out_size[0] / size[0]
        nearest = min(SCALES, key=lambda s: abs(s - scale))  # round(64 x 1.3) / 64 is 1.297: the scale it was rendered at
        scale = nearest if abs(nearest - scale) < 0.02 else scale
        moving_camera = any(not np.array_equal(cams[0].to_world, c.to_world) or cams[0].fov_x != c.fov_x for c in cams[1:])
        measured = {**flags, "moving_camera": moving_camera, "changing_lights": False}
        meta = {
            "format": FORMAT_NAME, "version": FORMAT_VERSION, "frames": len(numbers), "input_size": list(size),
            "output_size": list(out_size), "scale": float(scale), "spp": spp,
            "reference_spp": int(reference_spp) if refs else 0, "channels": list(CHANNELS),
            "contents": {k: v or bool((contents or {}).get(k, False)) for k, v in measured.items()},
            "per_frame": [{"camera": by_frame[n]["camera"], "jitter": by_frame[n]["jitter"], "seed": int(by_frame[n]["seed"]),
                           "time": float(by_frame[n]["time"])} for n in numbers],
            "scene": {"producer": "rtdenoise.data_gen.exr_import", "renderer": cam_data.get("producer"),
                      "source_frames": [numbers[0], numbers[-1]], "passes": sources, "absent": list(ABSENT),
                      **(scene or {})},
        }
        try:
            writer.write_meta(SequenceMeta.model_validate(meta))
        except Exception as e:
            raise MetadataError(f"{cameras}: the sequence metadata is not format v1: {e}".replace("\n", "; ")) from None
    return ImportResult(Path(out), len(numbers), sources)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("exr_dir", type=Path, metavar="EXR_DIR", help="folder of multilayer EXRs, one per frame "
                   "(name0001.exr: the trailing number is the frame), with the passes of docs/DATA.md")
    p.add_argument("--cameras", type=Path, required=True, help="camera file written by blender_camera.py "
                   "(blender -b scene.blend -P blender_camera.py -- cameras.json)")
    p.add_argument("--out", type=Path, required=True, help="sequence folder to write (format v1)")
    p.add_argument("--references", type=Path, default=None, help="folder of reference EXRs (Combined at output "
                   "size, same frame numbers)")
    p.add_argument("--reference-spp", type=int, default=None, help="samples per pixel of the references")
    p.add_argument("--spp", type=int, default=None, help="samples per pixel of the inputs (default: the camera "
                   "file's `samples`, else 1)")
    p.add_argument("--frames", type=parse_frames, default=None, metavar="A-B", help="only these frame numbers")
    p.add_argument("--layer", default=None, help="view layer to read (default: the only one in the files)")
    p.add_argument("--changing-lights", action="store_true", help="lights or materials change over the frames "
                   "(contents.changing_lights: the passes cannot show it)")
    p.add_argument("--overwrite", action="store_true", help="replace a non-empty --out")


def run(args: argparse.Namespace) -> int:
    r = import_sequence(args.exr_dir, args.cameras, args.out, args.references, args.spp, args.reference_spp,
                        args.frames, args.layer, contents={"changing_lights": args.changing_lights},
                        overwrite=args.overwrite)
    print(f"imported {r.frames} frames -> {r.path} (check it: rtdenoise validate {r.path})")
    return 0
