"""Blender -> format v1 on real Cycles renders (bpy, CPU): ``rtdenoise render-blender`` and ``rtdenoise import``.

The scene (data_gen/blender_scene.py) has a diffuse floor, wall and box, a glossy metal sphere moving +0.25 in x
per frame, an emissive panel and a camera that dollies and pans; 4 frames at 48x48, 1 spp, 256-spp references.
Every check is against the camera matrices and the scene's known animation, not against Cycles' own passes.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from rtdenoise.camera import pixel_centres, project, world_to_camera
from rtdenoise.data_gen.blender_scene import write_demo_blend
from rtdenoise.sequence import Sequence
from rtdenoise.validate import validate_sequence

FRAMES, SIZE = 4, (48, 48)
SPHERE_STEP = np.array([0.25, 0.0, 0.0])  # the sphere's motion per frame (blender_scene.build_demo_scene)
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def blend(tmp_path_factory) -> Path:
    return write_demo_blend(tmp_path_factory.mktemp("blender") / "demo.blend", FRAMES, SIZE)


@pytest.fixture(scope="module")
def blender_seq(blend) -> Sequence:
    from rtdenoise.data_gen.blender_render import render_blender

    out = blend.parent / "seq"
    render_blender(blend, out, spp=1, reference_spp=256)
    return Sequence(out)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", *map(str, args)], capture_output=True, text=True)


def _motion_error(seq: Sequence, t: int, mask_fn) -> np.ndarray:
    """|stored motion - (camera t-1's projection of p_prev - pixel_centre - jitter_t)| on the pixels mask_fn picks;
    p_prev = position_t for static geometry (mask_fn returns p_prev)."""
    f = seq.frame(t)
    p_prev, mask = mask_fn(f)
    prev = seq.camera(t - 1)
    pix, _ = project(p_prev, prev.to_world, prev.fov_x, seq.meta.input_size)
    expected = pix - pixel_centres(seq.meta.input_size, f.jitter, dtype=torch.float64)
    return (f.motion.double() - expected).norm(dim=1)[0][mask[0, 0]].numpy()


def test_render_blender_sequence_validates_and_says_what_is_absent(blender_seq):
    rep = validate_sequence(blender_seq.path)
    assert rep.ok, rep.summary()
    assert rep.stats["median projection error (px)"] < 0.01  # jitter through the lens shift lands where it says
    assert not {"specular_albedo", "roughness", "diffuse_hitdist", "specular_hitdist"} & set(blender_seq.channels)
    c = blender_seq.meta.contents
    assert c.specular and c.emission and c.moving_camera and c.moving_objects and not c.changing_lights
    jitters = [fm.jitter for fm in blender_seq.meta.per_frame]
    assert len(set(jitters)) == FRAMES and all(abs(x) <= 0.5 for j in jitters for x in j)  # Halton per frame
    assert blender_seq.meta.output_size == SIZE and blender_seq.meta.reference_spp == 256


def test_motion_reprojects_static_geometry_into_the_previous_frame(blender_seq):
    sphere = blender_seq.meta.scene["objects"]["sphere"]

    def static(f):
        return f.position.double(), (f.depth > 0) & (f.object_id != sphere)

    errors = np.concatenate([_motion_error(blender_seq, t, static) for t in range(1, FRAMES)])
    assert errors.size > 3 * 1500
    assert np.median(errors) < 0.01 and np.percentile(errors, 99) < 0.05, (np.median(errors), errors.max())
    assert blender_seq.frame(0).motion.abs().max() == 0


def test_motion_of_the_moving_sphere_follows_its_animation(blender_seq):
    sphere = blender_seq.meta.scene["objects"]["sphere"]

    def moved(f):
        return f.position.double() - torch.tensor(SPHERE_STEP).view(1, 3, 1, 1), (f.object_id == sphere)

    errors = np.concatenate([_motion_error(blender_seq, t, moved) for t in range(1, FRAMES)])
    assert errors.size > 3 * 50
    assert np.percentile(errors, 99) < 0.05, errors.max()


def test_motion_carries_the_previous_reference_onto_the_current_one(blender_seq):
    """Reference t-1 warped by the motion channel (what the methods do with their history) matches reference t on
    the static geometry better than the unwarped or the sign-flipped warp: the motion is in the references'
    convention too (unjittered output grid, previous minus current, y down). The margins are small because the
    camera moves ~1 px per frame, the sphere's shadow moves on the static floor and the references are noisy."""
    from rtdenoise.metrics import tonemap
    from rtdenoise.resample import warp_previous_output

    sphere = blender_seq.meta.scene["objects"]["sphere"]
    errors = {1.0: 0.0, 0.0: 0.0, -1.0: 0.0}  # motion scale -> squared error summed over frames 1..
    for t in range(1, FRAMES):
        f = blender_seq.frame(t, ["motion", "depth", "object_id"])
        prev, cur = blender_seq.reference(t - 1).color, blender_seq.reference(t).color
        _, inside = warp_previous_output(prev, f.motion, 1.0)
        static = ((inside > 0) & (f.depth > 0) & (f.object_id != sphere)).expand_as(cur)
        assert static.sum() > 3 * 1000
        for k in errors:
            warped, _ = warp_previous_output(prev, f.motion * k, 1.0)
            errors[k] += float(((tonemap(warped) - tonemap(cur))[static] ** 2).sum())
    assert errors[1.0] < 0.9 * errors[0.0] and errors[1.0] < 0.8 * errors[-1.0], errors


def test_background_motion_is_the_camera_rotation_of_the_ray(blender_seq):
    for t in range(1, FRAMES):
        f, prev = blender_seq.frame(t), blender_seq.camera(t - 1)
        miss = (f.depth <= 0)[0, 0]
        if not miss.any():
            continue
        cam = blender_seq.camera(t)
        w, h = SIZE
        k = 1 / (2 * np.tan(np.radians(float(cam.fov_x)) / 2))
        uv = pixel_centres(SIZE, f.jitter, dtype=torch.float64)[0]
        c = torch.stack([-(uv[0] / w - 0.5) / k, -(uv[1] / h - 0.5) / k * h / w, torch.ones_like(uv[0])])
        d = torch.einsum("ij,jhw->ihw", cam.to_world[0, :3, :3], c)[None]  # a direction: no translation
        far = prev.to_world[0, :3, 3].view(1, 3, 1, 1) + 1e6 * d
        pix, _ = project(far, prev.to_world, prev.fov_x, SIZE)
        err = (f.motion.double() - (pix - uv[None])).norm(dim=1)[0][miss]
        assert err.max() < 0.05


def test_depth_and_position_agree_with_the_camera_on_the_floor(blender_seq):
    """The floor is the plane z = 0: intersect each pixel's ray (through pixel_centre + jitter) with it."""
    floor = blender_seq.meta.scene["objects"]["floor"]
    for t in range(FRAMES):
        f, cam = blender_seq.frame(t), blender_seq.camera(t)
        m = ((f.object_id == floor) & (f.depth > 0))[0, 0]
        w, h = SIZE
        k = 1 / (2 * np.tan(np.radians(float(cam.fov_x)) / 2))
        uv = pixel_centres(SIZE, f.jitter, dtype=torch.float64)[0]
        c = torch.stack([-(uv[0] / w - 0.5) / k, -(uv[1] / h - 0.5) / k * h / w, torch.ones_like(uv[0])])
        d = torch.einsum("ij,jhw->ihw", cam.to_world[0, :3, :3], c)
        o = cam.to_world[0, :3, 3]
        hit = o.view(3, 1, 1) + (-o[2] / d[2]) * d  # ray-plane intersection
        assert (f.position[0].double() - hit).norm(dim=0)[m].max() < 1e-3
        z = world_to_camera(hit[None], cam.to_world)[0, 2]
        assert ((f.depth[0, 0].double() - z).abs() / z)[m].max() < 1e-4
        assert (f.position[0, 2].double()[m]).abs().max() < 1e-4


def test_colour_is_diffuse_plus_specular_plus_emission(blender_seq):
    for t in range(FRAMES):
        f = blender_seq.frame(t)
        s = f.diffuse.double() + f.specular.double() + f.emission.double()
        rel = ((s - f.color.double()).abs() / (f.color.double().abs() + 1e-3)).max()
        assert rel < 1e-5
        hit = (f.depth > 0).expand_as(f.color)
        assert f.specular[hit].sum() > 0 and f.diffuse[hit].sum() > 0 and f.emission.sum() > 0


@pytest.mark.parametrize("method", ["bilateral", "svgf", "asvgf", "relax", "neural"])
def test_every_method_denoises_the_blender_sequence(blender_seq, method):
    from rtdenoise.app.methods import run_method
    from rtdenoise.metrics import psnr

    refs = [blender_seq.reference(i).color for i in range(FRAMES)]
    noisy = np.mean([float(psnr(blender_seq.frame(i, ["color"]).color, refs[i])) for i in range(FRAMES)])
    frames, _ = run_method(method, blender_seq)
    outs = [o for _, o, _ in frames]
    assert len(outs) == FRAMES and all(torch.isfinite(o).all() for o in outs)
    got = np.mean([float(psnr(o, r)) for o, r in zip(outs, refs)])
    assert got > noisy + 1.0, (method, got, noisy)


def test_render_blender_at_scale_2_writes_references_at_twice_the_size(blend, tmp_path):
    r = _cli("render-blender", blend, "--out", tmp_path / "x2", "--frames", "1-2", "--scale", "2", "--reference-spp", "8",
             "--threads", "1")
    assert r.returncode == 0, r.stderr
    seq = Sequence(tmp_path / "x2")
    assert seq.meta.input_size == SIZE and seq.meta.output_size == (96, 96) and seq.meta.scale == 2.0 and len(seq) == 2
    assert validate_sequence(seq.path).ok and seq.reference(1).color.shape == (1, 3, 96, 96)


@pytest.mark.parametrize("name", ["interior", "metal_table", "lamps"])
def test_valset_scenes_have_a_moving_camera_and_interior_a_moving_object(name):
    """The val set's scenes (data_gen/blender_valset.py) as built, before any render: a camera format v1 can
    describe, a camera that moves every frame, and a keyed object other than the camera in ``interior`` only."""
    from rtdenoise.data_gen.blender_camera import check_camera
    from rtdenoise.data_gen.blender_render import _animated
    from rtdenoise.data_gen.blender_valset import SCENES

    scene = SCENES[name](3, (8, 8))
    assert check_camera(scene) == []
    poses = []
    for f in (1, 2, 3):
        scene.frame_set(f)
        poses.append(np.array(scene.camera.matrix_world))
    assert all(np.abs(a - b).max() > 1e-3 for a, b in zip(poses, poses[1:]))
    moving_objects, changing_lights = _animated(scene)
    assert moving_objects == (name == "interior") and not changing_lights


def test_render_blender_refuses_what_it_cannot_render_in_one_line(tmp_path):
    r = _cli("render-blender", tmp_path / "none.blend", "--out", tmp_path / "seq")
    assert r.returncode == 1 and "none.blend: no such .blend file" in r.stderr and "Traceback" not in r.stderr
    (tmp_path / "broken.blend").write_bytes(b"BLENDER but not really")
    r = _cli("render-blender", tmp_path / "broken.blend", "--out", tmp_path / "seq")
    assert r.returncode == 1 and "broken.blend: Blender cannot open it" in r.stderr and "Traceback" not in r.stderr


# ------------------------------------------------------------------------------------------------ import
RENDER_USER_EXRS = """
import sys, bpy
from rtdenoise.data_gen.blender_render import PASSES
bpy.ops.wm.open_mainfile(filepath=sys.argv[1])
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device, scene.cycles.samples, scene.cycles.seed = "CPU", 1, 7
scene.cycles.use_adaptive_sampling = scene.cycles.use_denoising = False
scene.cycles.pixel_filter_type, scene.cycles.filter_width = "BOX", 0.01
for p in PASSES:
    setattr(scene.view_layers[0], p, True)
scene.view_layers[0].cycles.denoising_store_passes = True
s = scene.render.image_settings
s.media_type, s.file_format, s.color_depth = "MULTI_LAYER_IMAGE", "OPEN_EXR_MULTILAYER", "32"
scene.render.filepath = sys.argv[2] + "/frame"
bpy.ops.render.render(animation=True)
"""

RUN_CAMERA_SCRIPT = """
import runpy, sys, bpy
blend, script, out = sys.argv[1:4]
bpy.ops.wm.open_mainfile(filepath=blend)
sys.argv = ["blender", "-b", blend, "-P", script, "--", out]  # what Blender's command line leaves in sys.argv
runpy.run_path(script, run_name="__main__")
"""


def test_import_of_cycles_exrs_and_the_camera_script_round_trips(blend, tmp_path):
    import OpenEXR

    exrs, cams = tmp_path / "exr", tmp_path / "cameras.json"
    r = subprocess.run([sys.executable, "-c", RENDER_USER_EXRS, blend, exrs], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    script = ROOT / "data_gen" / "blender_camera.py"
    r = subprocess.run([sys.executable, "-c", RUN_CAMERA_SCRIPT, blend, script, cams], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    cam_file = json.loads(cams.read_text())
    assert [e["frame"] for e in cam_file["frames"]] == [1, 2, 3, 4] and cam_file["samples"] == 1
    r = _cli("import", exrs, "--cameras", cams, "--out", tmp_path / "seq")
    assert r.returncode == 0, r.stderr
    seq = Sequence(tmp_path / "seq")
    rep = validate_sequence(seq.path)
    assert rep.ok, rep.summary()
    assert seq.meta.reference_spp == 0 and seq.meta.spp == 1 and len(seq) == FRAMES
    for t in range(FRAMES):
        assert seq.meta.per_frame[t].jitter == (0.0, 0.0)  # no lens shift: no jitter
        assert seq.meta.per_frame[t].camera.to_world == cam_file["frames"][t]["camera"]["to_world"]
        part = {k: c.pixels for p in OpenEXR.File(str(exrs / f"frame{t + 1:04d}.exr"), separate_channels=True).parts
                for k, c in p.channels.items()}
        combined = np.stack([part[f"ViewLayer.Combined.{c}"] for c in "RGB"]).astype(np.float32)
        assert np.array_equal(seq.frame(t, ["color"]).color[0].numpy(), combined)  # colour as Cycles wrote it

    def static(f):
        return f.position.double(), (f.depth > 0) & (f.object_id != 4)  # pass index 4: the sphere (blender_scene)

    errors = np.concatenate([_motion_error(seq, t, static) for t in range(1, FRAMES)])
    assert np.percentile(errors, 99) < 0.05


def test_import_names_the_file_and_pass_it_misses(tmp_path):
    from rtdenoise.data_gen.blender_camera import camera_file

    from rtdenoise.exr import write_exr

    (tmp_path / "exr").mkdir()
    write_exr(tmp_path / "exr" / "frame0001.exr", {"color": np.ones((3, 4, 4), np.float32)})
    cam = {"frame": 1, "camera": {"to_world": np.eye(4).tolist(), "fov_x": 40.0, "near": 0.1, "far": 100.0},
           "jitter": [0.0, 0.0], "time": 0.0, "seed": 0}
    (tmp_path / "cameras.json").write_text(json.dumps(camera_file([cam], (4, 4), "test")))
    r = _cli("import", tmp_path / "exr", "--cameras", tmp_path / "cameras.json", "--out", tmp_path / "seq")
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "frame0001.exr: no pass for 'color'" in r.stderr and "'Combined'" in r.stderr
    assert not (tmp_path / "seq").exists() and not (tmp_path / "seq.partial").exists()
