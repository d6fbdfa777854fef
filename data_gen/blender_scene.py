"""A small animated Blender scene built with ``bpy``: what the Blender tests render and docs/DATA.md shows.

    python -m rtdenoise.data_gen.blender_scene demo.blend [--frames 4] [--size 48]

A diffuse floor and back wall, a diffuse box (static), a glossy metal sphere moving across the floor, an emissive
panel (the emitter, with a dim world behind it), and a camera that dollies and pans: every buffer of format v1
that Cycles gives has something to show, and the static geometry lets a test check motion against the camera.
Object pass indices are 1..N in the order built (``rtdenoise render-blender`` assigns its own); Cycles at 1 spp.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def material(bpy, name: str, colour, roughness: float, metallic: float = 0.0, emission: float = 0.0):
    """A Principled BSDF material (emission in the base colour where ``emission`` > 0)."""
    m = bpy.data.materials.new(name)
    if m.node_tree is None:  # Blender < 5.0 makes node trees on request (5.0 always, and deprecates use_nodes)
        m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Metallic"].default_value = metallic
    if emission > 0:
        bsdf.inputs["Emission Color"].default_value = (*colour, 1.0)
        bsdf.inputs["Emission Strength"].default_value = emission
    return m


def reset_scene(frames: int, size: tuple[int, int], world_colour, world_strength: float = 1.0):
    """Reset ``bpy`` to an empty Cycles scene of frames 1..``frames`` at ``size``, 1 spp (the noisy input of a
    real-time denoiser; render-blender sets its own --spp), with a uniform world; returns (bpy, scene)."""
    import bpy

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, frames
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 1
    world = bpy.data.worlds.new("world")
    if world.node_tree is None:
        world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*world_colour, 1.0)
    bg.inputs["Strength"].default_value = world_strength
    scene.world = world
    return bpy, scene


def build_demo_scene(frames: int = 4, size: tuple[int, int] = (48, 48)):
    """Reset ``bpy`` to an empty scene and build the demo animation (frames 1..``frames``); returns the scene."""
    bpy, scene = reset_scene(frames, size, (0.05, 0.06, 0.08))

    def add(obj, material, index):
        obj.data.materials.append(material)
        obj.pass_index = index
        return obj

    bpy.ops.mesh.primitive_plane_add(size=8.0, location=(0, 0, 0))
    add(bpy.context.object, material(bpy, "floor", (0.7, 0.7, 0.65), 1.0), 1).name = "floor"
    bpy.ops.mesh.primitive_plane_add(size=8.0, location=(0, 3, 4), rotation=(1.5708, 0, 0))
    add(bpy.context.object, material(bpy, "wall", (0.6, 0.3, 0.2), 1.0), 2).name = "wall"
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(-1.2, 0.8, 0.5), rotation=(0, 0, 0.5))
    add(bpy.context.object, material(bpy, "box", (0.2, 0.5, 0.7), 1.0), 3).name = "box"
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.6, location=(0.4, 0.2, 0.6), segments=32, ring_count=16)
    sphere = add(bpy.context.object, material(bpy, "metal", (0.9, 0.8, 0.6), 0.3, metallic=1.0), 4)
    sphere.name = "sphere"
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_plane_add(size=1.2, location=(1.6, 2.9, 2.2), rotation=(1.5708, 0, 0))
    add(bpy.context.object, material(bpy, "lamp", (1.0, 0.9, 0.7), 1.0, emission=30.0), 5).name = "lamp"

    cam_data = bpy.data.cameras.new("camera")
    cam_data.lens, cam_data.sensor_width, cam_data.sensor_fit = 35.0, 36.0, "HORIZONTAL"
    cam_data.clip_start, cam_data.clip_end = 0.1, 100.0
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    for f in range(1, frames + 1):  # a key on every frame: the motion per frame is exact whatever the interpolation
        scene.frame_set(f)
        sphere.location = (0.4 + 0.25 * (f - 1), 0.2, 0.6)  # 0.25 per frame along x
        sphere.keyframe_insert("location")
        cam.location = (0.12 * (f - 1), -6.0 + 0.13 * (f - 1), 2.2)  # dolly in, drift right, pan
        cam.rotation_euler = (1.3, 0.0, 0.02 * (f - 1))
        cam.keyframe_insert("location")
        cam.keyframe_insert("rotation_euler")
    scene.frame_set(1)
    return scene


def write_demo_blend(path: str | Path, frames: int = 4, size: tuple[int, int] = (48, 48)) -> Path:
    """Build the demo scene and save it as a .blend file."""
    import bpy

    build_demo_scene(frames, size)
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path, help="the .blend file to write")
    p.add_argument("--frames", type=int, default=4)
    p.add_argument("--size", type=int, nargs=2, default=(48, 48), metavar=("W", "H"))
    a = p.parse_args(argv)
    print(f"wrote {write_demo_blend(a.out, a.frames, tuple(a.size))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
