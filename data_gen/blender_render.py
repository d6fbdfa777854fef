"""``rtdenoise render-blender SCENE.blend --out DIR``: render a Blender animation with Cycles (CPU) into format v1.

Per frame, two Cycles renders: the input at the scene's resolution (``--spp`` samples through one sub-pixel point:
a 0.01-px box filter, the camera shifted by the frame's Halton(2, 3) jitter, as data_gen's Mitsuba path) with
every pass :mod:`.exr_import` reads, and the reference at ``round(input x --scale)`` (``--reference-spp``
samples box-filtered over each pixel, no jitter). The camera of each frame is recorded with
:func:`.blender_camera.camera_record`; the EXRs and the camera file then go through the same conversion as
``rtdenoise import`` (so the two routes make the same sequence), and the Cycles files are removed.

What the scene gets changed for the render (in memory; the .blend is not written): Cycles on the CPU, adaptive
sampling, denoising, motion blur, compositing and the sequencer off (Cycles' Vector pass needs motion blur off),
the seed = the frame number, object pass indices 1..N in name order (the sequence's ``object_id``), and with
``--threads N`` a fixed number of render threads (default: Blender's automatic count, every core).
"""

from __future__ import annotations

import argparse
import logging
import os
import shutil
import sys
import time
from contextlib import contextmanager
from pathlib import Path

from rtdenoise.errors import ConfigError, FormatError

from .exr_import import import_sequence, parse_frames

log = logging.getLogger(__name__)

INPUT_FILTER_WIDTH = 0.01  # px, Cycles' smallest: every sample of a pixel goes through pixel_centre + jitter
REFERENCE_FILTER_WIDTH = 1.0  # px box: the format's reference (box-filtered over each output pixel)
PASSES = ("use_pass_z", "use_pass_position", "use_pass_normal", "use_pass_vector", "use_pass_object_index",
          "use_pass_diffuse_direct", "use_pass_diffuse_indirect", "use_pass_diffuse_color",
          "use_pass_glossy_direct", "use_pass_glossy_indirect", "use_pass_glossy_color",
          "use_pass_transmission_direct", "use_pass_transmission_indirect", "use_pass_transmission_color",
          "use_pass_emit", "use_pass_environment")
RENDERABLE = ("MESH", "CURVE", "SURFACE", "META", "FONT", "VOLUME", "POINTCLOUD", "CURVES")


@contextmanager
def quiet_stdout():
    """Blender's renderer prints a progress line per tile and sample to the process's stdout (C level): send it
    to /dev/null for the duration (its errors go to stderr and stay)."""
    sys.stdout.flush()
    saved, devnull = os.dup(1), os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def render_still(bpy, path: Path) -> float:
    """Render the current frame to ``path`` (the scene's image settings); returns the seconds it took."""
    bpy.context.scene.render.filepath = str(path)
    t0 = time.perf_counter()
    with quiet_stdout():
        bpy.ops.render.render(write_still=True)
    return time.perf_counter() - t0


def _configure(scene, threads: int = 0) -> dict[str, int]:
    """Cycles settings shared by both renders; returns {object name: pass index}."""
    scene.render.engine = "CYCLES"
    scene.render.threads_mode = "FIXED" if threads > 0 else "AUTO"
    if threads > 0:
        scene.render.threads = threads
    c = scene.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.use_animated_seed = False
    c.pixel_filter_type = "BOX"
    scene.render.use_motion_blur = False
    scene.render.film_transparent = False  # colour on a miss is the environment (docs/FORMAT.md)
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.resolution_percentage = 100
    for vl in scene.view_layers:
        for p in PASSES:
            setattr(vl, p, True)
        vl.cycles.denoising_store_passes = True  # Denoising Albedo, Denoising Normal
        vl.cycles.use_pass_volume_direct = vl.cycles.use_pass_volume_indirect = True  # in Combined, so in the split
    s = scene.render.image_settings
    s.media_type = "MULTI_LAYER_IMAGE"
    s.file_format = "OPEN_EXR_MULTILAYER"
    s.color_depth = "32"
    s.exr_codec = "ZIP"
    ids = {}
    for k, o in enumerate(sorted((o for o in scene.objects if o.type in RENDERABLE), key=lambda o: o.name), 1):
        o.pass_index = k
        ids[o.name] = k
    return ids


def _animated(scene) -> tuple[bool, bool]:
    """(moving_objects, changing_lights) from the scene's animation data: keyed objects other than the camera;
    keyed lights, light or world node trees and materials."""
    def keyed(idb):
        ad = getattr(idb, "animation_data", None)
        return ad is not None and (ad.action is not None or len(ad.drivers) > 0)

    objects = [o for o in scene.objects if o != scene.camera]
    moving = any(keyed(o) or (o.parent is not None and keyed(o.parent)) for o in objects if o.type != "LIGHT")
    lights = any(keyed(o) or keyed(o.data) for o in objects if o.type == "LIGHT")
    trees = [m.node_tree for m in _materials(scene)] + ([scene.world.node_tree] if scene.world and scene.world.node_tree else [])
    lights |= any(keyed(t) for t in trees if t is not None) or any(keyed(m) for m in _materials(scene))
    return moving, lights


def _materials(scene):
    seen = {}
    for o in scene.objects:
        for slot in getattr(o, "material_slots", []):
            if slot.material is not None:
                seen[slot.material.name] = slot.material
    return list(seen.values())


def render_blender(blend: Path, out: Path, frames: tuple[int, int] | None = None, spp: int = 1,
                   reference_spp: int = 256, scale: float = 1.0, overwrite: bool = False, threads: int = 0) -> dict:
    """Render ``blend``'s animation (``frames``: Blender frame numbers, inclusive; default its frame range) into
    the format-v1 sequence ``out`` with ``threads`` render threads (0: Blender's automatic count). Returns timings
    {input_s, reference_s} per frame and the import result."""
    from rtdenoise.atomic import StagedFolder
    from rtdenoise.camera import halton_jitter

    from .blender_camera import camera_file, camera_record, check_camera, render_size, shift_unit_pixels, write_json

    StagedFolder(out, overwrite, what="Blender sequence").check()  # before Blender loads anything
    blend = Path(blend)
    if not blend.is_file():
        raise FileNotFoundError(f"{blend}: no such .blend file")
    if spp < 1 or reference_spp < 0:
        raise ConfigError(f"--spp {spp} / --reference-spp {reference_spp}: expected spp >= 1, reference spp >= 0")
    if scale < 1:
        raise ConfigError(f"--scale {scale}: expected >= 1 (output = round(input x scale))")
    if threads < 0:
        raise ConfigError(f"--threads {threads}: expected >= 0 (0: every core)")
    import bpy

    try:
        with quiet_stdout():
            bpy.ops.wm.open_mainfile(filepath=str(blend.resolve()))
    except RuntimeError as e:
        raise FormatError(f"{blend}: Blender cannot open it ({str(e).strip().splitlines()[-1]})") from None
    scene = bpy.context.scene
    problems = check_camera(scene)
    if not problems:
        cam = scene.camera.data
        if abs(cam.shift_x) > 1e-9 or abs(cam.shift_y) > 1e-9:
            problems.append(f"camera {scene.camera.name!r} has a lens shift ({cam.shift_x}, {cam.shift_y}); "
                            "format v1 describes centred projections (render-blender uses the shift for jitter)")
    if problems:
        raise FormatError(f"{blend}: " + "; ".join(problems))
    first, last = frames or (scene.frame_start, scene.frame_end)
    if last < first:
        raise ConfigError(f"{blend}: frame range {first}-{last} is empty")
    ids = _configure(scene, threads)
    moving_objects, changing_lights = _animated(scene)
    size = render_size(scene)
    out_size = (max(1, round(size[0] * scale)), max(1, round(size[1] * scale)))
    unit = shift_unit_pixels(scene.camera.data, size)
    work = out.with_name(f".{out.name}.cycles.tmp{os.getpid()}")
    shutil.rmtree(work, ignore_errors=True)
    records, timings = [], {"input_s": [], "reference_s": []}
    try:
        for t, f in enumerate(range(first, last + 1)):
            scene.frame_set(f)
            jitter = halton_jitter(t)
            scene.render.resolution_x, scene.render.resolution_y = size
            scene.camera.data.shift_x, scene.camera.data.shift_y = jitter[0] / unit, -jitter[1] / unit
            scene.cycles.samples, scene.cycles.seed = spp, f
            scene.cycles.filter_width = INPUT_FILTER_WIDTH
            records.append(camera_record(scene, jitter))
            timings["input_s"].append(render_still(bpy, work / "input" / f"frame{f:04d}.exr"))
            if reference_spp > 0:
                scene.render.resolution_x, scene.render.resolution_y = out_size
                scene.camera.data.shift_x = scene.camera.data.shift_y = 0.0
                scene.cycles.samples, scene.cycles.seed = reference_spp, f + 0x5EED
                scene.cycles.filter_width = REFERENCE_FILTER_WIDTH
                timings["reference_s"].append(render_still(bpy, work / "reference" / f"frame{f:04d}.exr"))
        write_json(str(work / "cameras.json"), camera_file(records, size, f"blender {bpy.app.version_string} cycles", spp))
        result = import_sequence(
            work / "input", work / "cameras.json", out, work / "reference" if reference_spp > 0 else None, spp,
            reference_spp if reference_spp > 0 else None,
            contents={"moving_objects": moving_objects, "changing_lights": changing_lights},
            scene={"producer": "rtdenoise.data_gen.blender_render", "blend": str(blend), "blender_frames": [first, last],
                   "objects": ids, "jitter": "halton(2, 3) at index t + 1 minus 0.5, as lens shift",
                   "cycles": {"max_bounces": scene.cycles.max_bounces, "seed": "frame number"}},
            overwrite=overwrite)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return {**timings, "frames": result.frames, "path": str(result.path), "input_size": list(size),
            "output_size": list(out_size)}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("blend", type=Path, metavar="SCENE.blend", help="Blender file whose animation to render")
    p.add_argument("--out", type=Path, required=True, help="sequence folder to write (format v1)")
    p.add_argument("--frames", type=parse_frames, default=None, metavar="A-B",
                   help="Blender frame numbers, inclusive (default: the scene's frame range)")
    p.add_argument("--spp", type=int, default=1, help="samples per pixel of the input frames (default 1)")
    p.add_argument("--reference-spp", type=int, default=256, help="samples per pixel of the references (0: none)")
    p.add_argument("--scale", type=float, default=1.0, help="output / input size per axis of the references")
    p.add_argument("--threads", type=int, default=0, help="Cycles render threads (default 0: every core)")
    p.add_argument("--overwrite", action="store_true", help="replace a non-empty --out")


def run(args: argparse.Namespace) -> int:
    r = render_blender(args.blend, args.out, args.frames, args.spp, args.reference_spp, args.scale, args.overwrite,
                      args.threads)
    per_in = sum(r["input_s"]) / len(r["input_s"])
    per_ref = sum(r["reference_s"]) / len(r["reference_s"]) if r["reference_s"] else 0.0
    print(f"rendered {r['frames']} frames -> {r['path']} ({per_in:.2f} s/frame input, {per_ref:.2f} s/frame reference)")
    return 0
