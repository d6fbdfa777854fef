"""Write a scene's per-frame camera as an rtdenoise camera file: run inside Blender, beside your EXR render.

    blender -b scene.blend -P blender_camera.py -- cameras.json [--frames A-B]

Then ``rtdenoise import EXR_FOLDER --cameras cameras.json --out SEQ`` (docs/DATA.md, "Blender and other
renderers"). This file imports only ``bpy`` and the standard library, so Blender's own Python runs it as it is
(``python -m rtdenoise.data_gen.blender_camera`` does the same from the ``bpy`` module); ``rtdenoise
render-blender`` writes its camera file with the same :func:`camera_record`.

Conventions (docs/FORMAT.md): ``to_world`` is Mitsuba's (+z forward, +x to the viewer's left, +y up), i.e.
Blender's camera matrix with its x and z axes negated (a Blender camera looks down -Z with +X right); ``fov_x`` is
the horizontal field of view from the lens, sensor and sensor fit; ``near``/``far`` the clip distances; ``jitter``
the camera's lens shift in pixels (x right, y down): a shift is how a sub-pixel jitter reaches Cycles, and a shift
of more than half a pixel (an off-centre projection, which format v1 cannot describe) is refused on import.
"""

from __future__ import annotations

import json
import math
import os
import sys

CAMERA_FILE_FORMAT = "rtdenoise-camera"
CAMERA_FILE_VERSION = 1


def render_size(scene) -> tuple[int, int]:
    """The output resolution in pixels (resolution x percentage)."""
    r = scene.render
    return (int(r.resolution_x * r.resolution_percentage / 100), int(r.resolution_y * r.resolution_percentage / 100))


def shift_unit_pixels(cam_data, size: tuple[int, int]) -> float:
    """Pixels per unit of lens shift: shift is a fraction of the sensor-fit dimension (the larger one for AUTO)."""
    w, h = size
    fit = cam_data.sensor_fit
    return float(w if fit == "HORIZONTAL" or (fit == "AUTO" and w >= h) else h)


def fov_x_degrees(cam_data, size: tuple[int, int]) -> float:
    w, h = size
    fit = cam_data.sensor_fit
    if fit == "HORIZONTAL" or (fit == "AUTO" and w >= h):
        return math.degrees(2 * math.atan(cam_data.sensor_width / (2 * cam_data.lens)))
    sensor = cam_data.sensor_width if fit == "AUTO" else cam_data.sensor_height  # fitted to the height
    half_y = sensor / (2 * cam_data.lens)
    return math.degrees(2 * math.atan(half_y * w / h))


def check_camera(scene) -> list[str]:
    """What of this scene's camera format v1 cannot describe (empty: nothing)."""
    cam = scene.camera
    if cam is None:
        return ["the scene has no camera (scene.camera)"]
    problems = []
    if cam.data.type != "PERSP":
        problems.append(f"camera {cam.name!r} is {cam.data.type}; format v1 describes perspective cameras (PERSP)")
    if abs(scene.render.pixel_aspect_x - scene.render.pixel_aspect_y) > 1e-6:
        problems.append(f"render.pixel_aspect {scene.render.pixel_aspect_x}:{scene.render.pixel_aspect_y}; "
                        "format v1 has square pixels")
    return problems


def camera_to_world(cam) -> list[list[float]]:
    """Blender's camera matrix (scale removed) in Mitsuba's convention: columns (-X, +Y, -Z, origin)."""
    m = cam.matrix_world
    cols = []
    for k, sign in ((0, -1.0), (1, 1.0), (2, -1.0)):
        v = [m[r][k] for r in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        cols.append([sign * x / n for x in v])
    origin = [m[r][3] for r in range(3)]
    return [[cols[0][r], cols[1][r], cols[2][r], origin[r]] for r in range(3)] + [[0.0, 0.0, 0.0, 1.0]]


def camera_record(scene, jitter: tuple[float, float] | None = None) -> dict:
    """The current frame's camera entry: {frame, camera {to_world, fov_x, near, far}, jitter, time, seed}.

    ``jitter``: the sub-pixel offset in pixels when the caller set it (render-blender); else read from the lens
    shift (x right, y down; Blender's shift_y is up)."""
    cam = scene.camera
    size = render_size(scene)
    if jitter is None:
        unit = shift_unit_pixels(cam.data, size)
        jitter = (cam.data.shift_x * unit, -cam.data.shift_y * unit)
    fps = scene.render.fps / scene.render.fps_base
    cycles = getattr(scene, "cycles", None)
    seed = int(getattr(cycles, "seed", 0)) + (scene.frame_current if getattr(cycles, "use_animated_seed", False) else 0)
    return {
        "frame": int(scene.frame_current),
        "camera": {"to_world": camera_to_world(cam), "fov_x": fov_x_degrees(cam.data, size),
                   "near": float(cam.data.clip_start), "far": float(cam.data.clip_end)},
        "jitter": [float(jitter[0]), float(jitter[1])],
        "time": scene.frame_current / fps,
        "seed": seed,
    }


def camera_file(records: list[dict], size: tuple[int, int], producer: str, samples: int | None = None) -> dict:
    """The camera file: every frame's :func:`camera_record`, the render size and (``samples``) the spp of the
    frames, which ``rtdenoise import`` takes as the sequence's ``spp``."""
    extra = {} if samples is None else {"samples": int(samples)}
    return {"format": CAMERA_FILE_FORMAT, "version": CAMERA_FILE_VERSION, "size": list(size), "producer": producer,
            **extra, "frames": records}


def write_json(path: str, data: dict) -> None:
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as fh:
        json.dump(data, fh, indent=1)
    os.replace(tmp, path)


def write_camera_file(scene, path: str, frames: tuple[int, int] | None = None) -> dict:
    """Step through ``frames`` (default: the scene's frame range) and write every frame's camera to ``path``."""
    import bpy

    problems = check_camera(scene)
    if problems:
        raise ValueError("; ".join(problems))
    first, last = frames or (scene.frame_start, scene.frame_end)
    records = []
    for f in range(first, last + 1):
        scene.frame_set(f)
        records.append(camera_record(scene))
    cycles = getattr(scene, "cycles", None)
    samples = cycles.samples if cycles is not None and scene.render.engine == "CYCLES" else None
    data = camera_file(records, render_size(scene), f"blender {bpy.app.version_string}", samples)
    write_json(path, data)
    return data


def _parse(argv: list[str]) -> tuple[str, tuple[int, int] | None]:
    if not argv:
        raise SystemExit("usage: blender -b scene.blend -P blender_camera.py -- cameras.json [--frames A-B]")
    frames = None
    if "--frames" in argv:
        a, b = argv[argv.index("--frames") + 1].split("-")
        frames = (int(a), int(b))
    return argv[0], frames


if __name__ == "__main__":
    import bpy

    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    out, frames = _parse(args)
    d = write_camera_file(bpy.context.scene, out, frames)
    print(f"wrote {out}: {len(d['frames'])} frames, {d['size'][0]}x{d['size'][1]}")
