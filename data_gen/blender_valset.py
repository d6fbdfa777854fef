"""The Blender val set: three animated scenes built with ``bpy``, rendered by ``render-blender`` into format v1.

    python -m rtdenoise.data_gen.blender_valset --out out/data/blender_val [--frames 16] [--size 96]
        [--reference-spp 512] [--scale 1] [--threads 1] [--scenes interior metal_table lamps]

Each scene stresses a different part of a denoiser, and every one has a moving camera:

- ``interior``: a closed room lit only by one area light (Cycles light object, not seen by the camera): diffuse
  coloured walls, a glossy dielectric floor (roughness 0.12) and a diffuse cube that slides and turns (the moving
  object); almost all light is indirect. The camera trucks left to right and pans.
- ``metal_table``: metals of roughness 0.03-0.4 (chrome, gold, copper, brushed aluminium) and a glossy black
  dielectric on a diffuse table under a sky-coloured world, a sun and a large emissive softbox; the camera orbits
  the table (4 degrees per frame). Specular-heavy, static geometry.
- ``lamps``: a dark room (black world) lit by six small bright emissive spheres (radius 0.05, strength 150-400):
  fireflies, emitters seen directly (``emission``) and light that reaches most pixels through one bounce; the
  camera dollies in and tilts.

Writes ``OUT/blend/NAME.blend`` and the sequence ``OUT/NAME_x{scale}`` per scene (a complete sequence is kept:
re-running renders only what is missing), and ``OUT/render_cost.json`` with the seconds per frame of each render.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from .blender_scene import material, reset_scene

FRAMES, SIZE = 16, (96, 96)


def _add(bpy, name: str, material):
    obj = bpy.context.object
    obj.name = name
    obj.data.materials.append(material)
    return obj


def _camera(bpy, scene, lens: float):
    data = bpy.data.cameras.new("camera")
    data.lens, data.sensor_width, data.sensor_fit = lens, 36.0, "HORIZONTAL"
    data.clip_start, data.clip_end = 0.05, 100.0
    cam = bpy.data.objects.new("camera", data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def _look_at(cam, location, target) -> None:
    """Place ``cam`` at ``location`` looking at ``target`` (Blender cameras look down -z with +y up)."""
    from mathutils import Vector

    cam.location = location
    previous = cam.rotation_euler.copy()
    cam.rotation_euler = (Vector(target) - Vector(location)).to_track_quat("-Z", "Y").to_euler("XYZ", previous)


def _key_every_frame(scene, frames: int, pose) -> None:
    """Call ``pose(t)`` (t = 0..frames-1) at Blender frame t + 1 and key the objects it returns: a key per frame
    makes the motion between frames exact whatever the interpolation."""
    for t in range(frames):
        scene.frame_set(t + 1)
        for obj, paths in pose(t):
            for path in paths:
                obj.keyframe_insert(path)
    scene.frame_set(1)


def build_interior(frames: int = FRAMES, size: tuple[int, int] = SIZE):
    """The closed room of the module docstring; returns the scene."""
    bpy, scene = reset_scene(frames, size, (0.0, 0.0, 0.0), 0.0)
    half, height = 3.0, 3.0
    walls = [  # (name, location, rotation, colour): every plane's normal faces into the room
        ("ceiling", (0, 0, height), (math.pi, 0, 0), (0.8, 0.8, 0.8)),
        ("wall_back", (0, half, height / 2), (math.pi / 2, 0, 0), (0.75, 0.25, 0.2)),
        ("wall_front", (0, -half, height / 2), (-math.pi / 2, 0, 0), (0.7, 0.7, 0.7)),
        ("wall_left", (-half, 0, height / 2), (0, math.pi / 2, 0), (0.25, 0.6, 0.3)),
        ("wall_right", (half, 0, height / 2), (0, -math.pi / 2, 0), (0.75, 0.75, 0.7)),
    ]
    bpy.ops.mesh.primitive_plane_add(size=2 * half, location=(0, 0, 0))
    _add(bpy, "floor", material(bpy, "floor", (0.45, 0.42, 0.4), 0.12))
    for name, loc, rot, colour in walls:
        bpy.ops.mesh.primitive_plane_add(size=2 * half, location=loc, rotation=rot)
        _add(bpy, name, material(bpy, name, colour, 1.0))
    bpy.ops.mesh.primitive_cylinder_add(radius=0.35, depth=1.2, location=(1.3, 1.4, 0.6), vertices=32)
    _add(bpy, "pillar", material(bpy, "pillar", (0.2, 0.35, 0.75), 0.8))
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_cube_add(size=0.7, location=(-1.2, 0.6, 0.35))
    cube = _add(bpy, "cube", material(bpy, "cube", (0.85, 0.7, 0.2), 1.0))
    light_data = bpy.data.lights.new("panel", type="AREA")
    light_data.size, light_data.energy = 1.2, 120.0
    light = bpy.data.objects.new("panel", light_data)
    light.location = (0.0, 0.8, height - 0.02)  # an area light emits down its -z
    scene.collection.objects.link(light)
    cam = _camera(bpy, scene, 22.0)

    def pose(t):
        cube.location = (-1.2 + 0.1 * t, 0.6 - 0.03 * t, 0.35)  # 0.1 per frame along x
        cube.rotation_euler = (0, 0, 0.06 * t)
        _look_at(cam, (-1.0 + 0.09 * t, -2.6, 1.5), (0.3 * math.sin(0.15 * t), 1.0, 0.8))
        return [(cube, ("location", "rotation_euler")), (cam, ("location", "rotation_euler"))]

    _key_every_frame(scene, frames, pose)
    return scene


def build_metal_table(frames: int = FRAMES, size: tuple[int, int] = SIZE):
    """The metal table of the module docstring; returns the scene."""
    bpy, scene = reset_scene(frames, size, (0.45, 0.55, 0.7), 0.8)
    bpy.ops.mesh.primitive_plane_add(size=20.0, location=(0, 0, 0))
    _add(bpy, "floor", material(bpy, "floor", (0.3, 0.3, 0.32), 0.9))
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0.74))
    top = _add(bpy, "table", material(bpy, "table", (0.55, 0.35, 0.2), 0.6))
    top.scale = (2.4, 1.4, 0.08)
    z = 0.78
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.22, location=(-0.6, 0.1, z + 0.22), segments=48, ring_count=24)
    _add(bpy, "chrome", material(bpy, "chrome", (0.95, 0.95, 0.95), 0.03, metallic=1.0))
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_torus_add(major_radius=0.2, minor_radius=0.07, location=(0.05, -0.3, z + 0.07))
    _add(bpy, "gold", material(bpy, "gold", (1.0, 0.77, 0.34), 0.15, metallic=1.0))
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_cylinder_add(radius=0.16, depth=0.5, location=(0.55, 0.25, z + 0.25), vertices=48)
    _add(bpy, "copper", material(bpy, "copper", (0.95, 0.64, 0.54), 0.35, metallic=1.0))
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_cone_add(radius1=0.15, depth=0.4, location=(0.8, -0.35, z + 0.2), vertices=48)
    _add(bpy, "aluminium", material(bpy, "aluminium", (0.91, 0.92, 0.92), 0.4, metallic=1.0))
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_cube_add(size=0.3, location=(-0.1, 0.35, z + 0.15), rotation=(0, 0, 0.6))
    _add(bpy, "lacquer", material(bpy, "lacquer", (0.02, 0.02, 0.02), 0.05))
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(-1.5, 1.8, 2.6), rotation=(-2.2, 0, -0.7))
    _add(bpy, "softbox", material(bpy, "softbox", (1.0, 0.95, 0.9), 1.0, emission=6.0))
    sun_data = bpy.data.lights.new("sun", type="SUN")
    sun_data.energy, sun_data.angle = 3.0, math.radians(5.0)
    sun = bpy.data.objects.new("sun", sun_data)
    sun.rotation_euler = (0.7, 0.3, 2.2)
    scene.collection.objects.link(sun)
    cam = _camera(bpy, scene, 45.0)

    def pose(t):
        a = math.radians(-30.0 + 4.0 * t)  # orbit: 4 degrees per frame around the table's centre
        _look_at(cam, (2.6 * math.sin(a), -2.6 * math.cos(a), 1.7), (0.0, 0.0, 0.85))
        return [(cam, ("location", "rotation_euler"))]

    _key_every_frame(scene, frames, pose)
    return scene


def build_lamps(frames: int = FRAMES, size: tuple[int, int] = SIZE):
    """The dark room with small lamps of the module docstring; returns the scene."""
    bpy, scene = reset_scene(frames, size, (0.0, 0.0, 0.0), 0.0)
    bpy.ops.mesh.primitive_plane_add(size=10.0, location=(0, 0, 0))
    _add(bpy, "floor", material(bpy, "floor", (0.5, 0.5, 0.5), 0.35))
    bpy.ops.mesh.primitive_plane_add(size=10.0, location=(0, 2.5, 2.5), rotation=(math.pi / 2, 0, 0))
    _add(bpy, "wall", material(bpy, "wall", (0.6, 0.55, 0.5), 1.0))
    bpy.ops.mesh.primitive_plane_add(size=10.0, location=(-2.5, 0, 2.5), rotation=(0, math.pi / 2, 0))
    _add(bpy, "wall_left", material(bpy, "wall_left", (0.3, 0.35, 0.6), 1.0))
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 1.6, 0.45))
    shelf = _add(bpy, "shelf", material(bpy, "shelf", (0.5, 0.3, 0.2), 0.7))
    shelf.scale = (3.0, 0.6, 0.9)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, location=(0.9, 0.4, 0.3), segments=32, ring_count=16)
    _add(bpy, "ball", material(bpy, "ball", (0.8, 0.8, 0.8), 0.2, metallic=1.0))
    bpy.ops.object.shade_smooth()
    lamps = [((-1.2, 1.5, 1.0), (1.0, 0.6, 0.3), 300.0), ((-0.4, 1.5, 1.0), (1.0, 0.9, 0.7), 150.0),
             ((0.4, 1.5, 1.0), (0.4, 0.7, 1.0), 400.0), ((1.2, 1.5, 1.0), (1.0, 0.4, 0.4), 250.0),
             ((-1.8, 0.2, 1.8), (1.0, 0.85, 0.6), 200.0), ((0.2, -0.3, 0.05), (0.6, 1.0, 0.6), 300.0)]
    for k, (loc, colour, strength) in enumerate(lamps):
        bpy.ops.mesh.primitive_uv_sphere_add(radius=0.05, location=loc, segments=16, ring_count=8)
        _add(bpy, f"lamp{k}", material(bpy, f"lamp{k}", colour, 1.0, emission=strength))
    cam = _camera(bpy, scene, 30.0)

    def pose(t):
        _look_at(cam, (0.6 - 0.05 * t, -3.2 + 0.08 * t, 1.0 + 0.02 * t), (0.0, 1.2, 0.9 - 0.02 * t))
        return [(cam, ("location", "rotation_euler"))]

    _key_every_frame(scene, frames, pose)
    return scene


SCENES = {"interior": build_interior, "metal_table": build_metal_table, "lamps": build_lamps}


def write_blend(name: str, path: Path, frames: int = FRAMES, size: tuple[int, int] = SIZE) -> Path:
    """Build scene ``name`` of :data:`SCENES` and save it as ``path``."""
    import bpy

    SCENES[name](frames, size)
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    return path


def make_valset(out: Path, scenes=tuple(SCENES), frames: int = FRAMES, size: tuple[int, int] = SIZE, spp: int = 1,
                reference_spp: int = 512, scales=(1.0,), threads: int = 0) -> dict:
    """Write the .blend files and render every (scene, scale) sequence that is not complete yet; returns the cost
    record of the sequences rendered in this call (all of them in ``OUT/render_cost.json``)."""
    from rtdenoise.sequence import Sequence

    from .blender_render import quiet_stdout, render_blender

    rendered = {}
    out = Path(out)
    cost_path = out / "render_cost.json"
    for name in scenes:
        for scale in scales:
            seq = out / f"{name}_x{scale:g}"
            try:
                if len(Sequence(seq)) == frames:
                    print(f"{seq}: complete, kept")
                    continue
            except Exception:  # absent or incomplete: render it again
                pass
            with quiet_stdout():
                blend = write_blend(name, out / "blend" / f"{name}.blend", frames, size)
            t0 = time.perf_counter()
            r = render_blender(blend, seq, spp=spp, reference_spp=reference_spp, scale=scale, overwrite=True,
                               threads=threads)
            cost = json.loads(cost_path.read_text()) if cost_path.is_file() else {}  # another process may add
            cost[seq.name] = {"input_size": r["input_size"], "output_size": r["output_size"], "spp": spp,
                              "reference_spp": reference_spp, "threads": threads, "frames": r["frames"],
                              "input_s_per_frame": sum(r["input_s"]) / len(r["input_s"]),
                              "reference_s_per_frame": sum(r["reference_s"]) / max(1, len(r["reference_s"])),
                              "total_s": time.perf_counter() - t0, "date": time.strftime("%Y-%m-%d")}
            cost_path.write_text(json.dumps(cost, indent=1))
            c = rendered[seq.name] = cost[seq.name]
            print(f"{seq}: {r['frames']} frames, {c['input_s_per_frame']:.2f} s/frame input, "
                  f"{c['reference_s_per_frame']:.1f} s/frame reference", flush=True)
    return rendered


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, required=True, help="folder of the sequences (one per scene and scale)")
    p.add_argument("--scenes", nargs="+", choices=list(SCENES), default=list(SCENES))
    p.add_argument("--frames", type=int, default=FRAMES)
    p.add_argument("--size", type=int, nargs=2, default=SIZE, metavar=("W", "H"), help="input size")
    p.add_argument("--spp", type=int, default=1)
    p.add_argument("--reference-spp", type=int, default=512)
    p.add_argument("--scale", type=float, nargs="+", default=[1.0], help="reference scales (one sequence each)")
    p.add_argument("--threads", type=int, default=0, help="Cycles render threads (default 0: every core)")
    a = p.parse_args(argv)
    make_valset(a.out, a.scenes, a.frames, tuple(a.size), a.spp, a.reference_spp, a.scale, a.threads)
    return 0


if __name__ == "__main__":
    sys.exit(main())
