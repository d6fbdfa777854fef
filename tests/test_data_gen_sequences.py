"""Acceptance of rendered sequences against independent geometry: motion vectors, projection, jitter, split,
format validity. Every family is rendered once per session (64x64, 3 frames, 1 spp) and shared by the tests."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from rtdenoise.camera import halton_jitter, pixel_centres, project
from rtdenoise.data_gen.mitsuba_env import init_mitsuba
from rtdenoise.sequence import Sequence

FAMILIES = ["smoke", "diffuse_box", "glossy_gallery", "mirror_glass", "small_lights", "disocclusion", "light_switch", "random"]
SIZE = (128, 128)  # bilinear lookups of position on receding planes need this many pixels for 1e-3
FRAMES = 3


@pytest.fixture(scope="session")
def family_renders(tmp_path_factory):
    """{family (or smoke_x2): (sequence folder, SceneSpec)} rendered through the real loop (render_jobs)."""
    init_mitsuba()
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.render import render_jobs

    out = tmp_path_factory.mktemp("families")
    jobs = [SequenceConfig(name=f, family=f, seed=3, frames=FRAMES, output_size=SIZE, reference_spp=1, reshade=True,
                           max_depth=4).job() for f in FAMILIES]
    # motion is in input pixels: one upscaling sequence (input 128x128 -> output 256x256) checks that too
    jobs.append(SequenceConfig(name="smoke_x2", family="smoke", seed=3, frames=FRAMES, output_size=(2 * SIZE[0], 2 * SIZE[1]),
                               scale=2, reference_spp=1, max_depth=4).job())
    render_jobs(jobs, out, progress=False)
    return {j.name: (out / j.name, j.source) for j in jobs}


def bilinear(img: torch.Tensor, xy: torch.Tensor) -> torch.Tensor:
    """Sample img (C, H, W) at continuous pixel coordinates xy (2, N) where pixel i's sample sits at i (float64)."""
    c, h, w = img.shape
    grid = torch.stack([(xy[0] + 0.5) / w * 2 - 1, (xy[1] + 0.5) / h * 2 - 1], -1).view(1, 1, -1, 2)
    return F.grid_sample(img[None].double(), grid.double(), mode="bilinear", align_corners=False, padding_mode="border")[0, :, 0]


def taps(img: torch.Tensor, xy: torch.Tensor) -> torch.Tensor:
    """The 4 nearest samples (4, C, N) of a bilinear lookup at xy."""
    c, h, w = img.shape
    x0, y0 = torch.floor(xy[0]).long(), torch.floor(xy[1]).long()
    out = []
    for dx in (0, 1):
        for dy in (0, 1):
            xi, yi = (x0 + dx).clamp(0, w - 1), (y0 + dy).clamp(0, h - 1)
            out.append(img[:, yi, xi])
    return torch.stack(out)


def scene_size(scene) -> float:
    """Diagonal of the scene's bounding box (from Mitsuba), the unit of the motion-vector tolerance."""
    bbox = scene.load(0).bbox()
    return float(np.linalg.norm(np.array(bbox.max) - np.array(bbox.min)))


@pytest.mark.slow
@pytest.mark.parametrize("family", FAMILIES + ["smoke_x2"])
def test_motion_vectors_find_the_previous_position_of_each_surface_point(family_renders, family):
    """p_prev = M(t-1) M(t)^-1 p from the scene's own object transforms; the previous frame's position, looked up
    bilinearly at pixel + motion, must be p_prev within 1e-3 of the scene size on >= 99% of the pixels seen in both
    frames: same object id on all four taps, not occluded (previous depth agrees within 1%), and the four taps on
    one smooth piece of surface (normals within 18 degrees: across a cube's edge a bilinear blend of positions is
    no surface point at all)."""
    folder, scene = family_renders[family]
    seq = Sequence(folder)
    assert seq.meta.contents.moving_camera or seq.meta.contents.moving_objects
    size = scene_size(scene)
    movers = [i + 1 for i in range(len(scene.object_names())) if not np.array_equal(scene.transform(i + 1, 0), scene.transform(i + 1, 1))]
    checked_movers = 0
    for t in range(1, FRAMES):
        cur, prev = seq.frame(t), seq.frame(t - 1)
        w, h = seq.meta.input_size
        p = cur.position[0].double().view(3, -1)
        oid = cur.object_id[0, 0].view(-1).long()
        hit = cur.depth[0, 0].view(-1) > 0
        p_prev = torch.zeros_like(p)
        for o in torch.unique(oid[hit]).tolist():
            m = torch.from_numpy(scene.transform(o, t - 1) @ np.linalg.inv(scene.transform(o, t)))
            sel = hit & (oid == o)
            p_prev[:, sel] = m[:3, :3] @ p[:, sel] + m[:3, 3:4]
        # where frame t-1 sampled the point: pixel centre + jitter_t + motion, in frame t-1's sample grid
        xy = (pixel_centres((w, h), cur.jitter, torch.float64) + cur.motion.double())[0].view(2, -1)
        xy = xy - 0.5 - prev.jitter.double().view(2, 1)
        inside = (xy[0] >= 0) & (xy[0] <= w - 1) & (xy[1] >= 0) & (xy[1] <= h - 1)
        same_object = (taps(prev.object_id[0], xy)[:, 0] == oid.double()).all(0)
        tap_normals = taps(prev.normal[0].double(), xy)
        smooth = (tap_normals * tap_normals[:1]).sum(1).min(0).values > 0.95
        cam = seq.camera(t - 1)
        _, z_prev = project(p_prev.view(1, 3, 1, -1), cam.to_world, cam.fov_x, (w, h))
        looked_up = bilinear(prev.position[0], xy)
        depth_prev = bilinear(prev.depth[0], xy)[0]
        visible = hit & inside & same_object & smooth & ((depth_prev - z_prev.view(-1)).abs() < 0.01 * z_prev.view(-1).abs())
        err = (looked_up - p_prev).norm(dim=0)[visible]
        assert visible.sum() > 0.3 * w * h, f"{family} t={t}: only {int(visible.sum())} pixels seen in both frames"
        frac = (err < 1e-3 * size).double().mean().item()
        assert frac >= 0.99, f"{family} t={t}: {frac:.4f} of pixels within tolerance (median err {err.median():.2e})"
        checked_movers += sum(int((visible & (oid == m)).sum()) for m in movers)
    if seq.meta.contents.moving_objects:
        assert checked_movers > 20, f"{family}: the moving objects were barely checked ({checked_movers} pixels)"


@pytest.mark.slow
def test_background_motion_is_camera_rotation_only(family_renders):
    """A miss is a point at infinity: its motion is the previous camera's projection of the ray direction."""
    folder, _ = family_renders["mirror_glass"]  # its camera pans: the open front of the room shows background
    seq = Sequence(folder)
    f = seq.frame(1)
    w, h = seq.meta.input_size
    miss = (f.depth[0, 0] == 0).view(-1)
    assert miss.sum() > 0
    cur, prev = seq.camera(1), seq.camera(0)
    xy = pixel_centres((w, h), f.jitter, torch.float64)[0].view(2, -1)[:, miss]
    tan_half = math.tan(math.radians(cur.fov_x.item()) / 2)
    d_cam = torch.stack([(0.5 - xy[0] / w) * 2 * tan_half, (0.5 - xy[1] / h) * 2 * tan_half * h / w, torch.ones_like(xy[0])])
    far_point = cur.to_world[0, :3, :3] @ d_cam * 1e7 + cur.to_world[0, :3, 3:4]
    expected, _ = project(far_point.view(1, 3, 1, -1), prev.to_world, prev.fov_x, (w, h))
    got = xy + f.motion[0].double().view(2, -1)[:, miss]
    assert (expected.view(2, -1) - got).abs().max() < 1e-3


def test_first_frame_has_zero_motion(family_renders):
    for family, (folder, _) in family_renders.items():
        assert Sequence(folder).frame(0, ["motion"]).motion.abs().max() == 0, family


@pytest.mark.slow
@pytest.mark.parametrize("family", ["smoke", "glossy_gallery"])
def test_position_projects_onto_its_pixel_sample(family_renders, family):
    """A world point (the stored position) projected with the stored camera lands on pixel centre + jitter."""
    seq = Sequence(family_renders[family][0])
    for t in range(FRAMES):
        f = seq.frame(t)
        cam = seq.camera(t)
        px, z = project(f.position.double(), cam.to_world, cam.fov_x, tuple(seq.meta.input_size))
        hit = f.depth[0, 0] > 0
        target = pixel_centres(tuple(seq.meta.input_size), f.jitter, torch.float64)
        assert (px - target)[0][:, hit].abs().max() < 5e-3
        # depth is view-space z of position
        assert (z[0, 0][hit] - f.depth[0, 0][hit].double()).abs().max() < 1e-4


def test_stored_jitter_is_halton_2_3_from_index_one(family_renders):
    seq = Sequence(family_renders["smoke"][0])
    for t, fm in enumerate(seq.meta.per_frame):
        assert fm.jitter == pytest.approx(halton_jitter(t), abs=1e-12)
    assert seq.meta.per_frame[0].jitter == pytest.approx((0.0, 1 / 3 - 0.5))


def test_color_is_diffuse_plus_specular_plus_emission_bit_exactly(family_renders):
    for family, (folder, _) in family_renders.items():
        seq = Sequence(folder)
        for t in range(FRAMES):
            f = seq.frame(t, ["color", "diffuse", "specular", "emission"], dtype=None)
            assert torch.equal(f.color, f.diffuse + f.specular + f.emission), f"{family} frame {t}"


def test_first_reshade_equals_color_and_later_ones_differ_only_where_the_scene_changed(family_renders):
    """reshade(t) = frame t-1's rays and seed in frame t's scene: on a static scene it would equal color(t-1)."""
    seq = Sequence(family_renders["light_switch"][0])  # the camera shakes: reshade must follow camera t-1, not t
    f0 = seq.frame(0, ["color", "reshade"], dtype=None)
    assert torch.equal(f0.color, f0.reshade)
    f1, f2 = seq.frame(1, ["color", "reshade"]), seq.frame(2, ["color", "reshade"])
    # lights switch at frame 2 (switch_at default): before that nothing but the camera changes
    assert torch.equal(f1.reshade, f0.color.float())  # same rays, same seed, same scene: the same numbers
    assert not torch.allclose(f2.reshade, f1.color, atol=1e-2)


def test_contents_flags_follow_the_scene(family_renders):
    c = {f: Sequence(p).meta.contents for f, (p, _) in family_renders.items()}
    assert not c["diffuse_box"].specular and c["glossy_gallery"].specular and c["mirror_glass"].specular
    assert c["light_switch"].changing_lights and not c["smoke"].changing_lights
    assert c["disocclusion"].moving_camera  # hand-held shake moves the camera
    assert all(x.emission for x in c.values())


def test_validate_passes_on_every_family(family_renders):
    from rtdenoise.validate import validate_sequence  # the format owner's checker (rtdenoise validate)

    for family, (folder, _) in family_renders.items():
        report = validate_sequence(folder)
        assert report.ok, f"{family}: {report.problems}"


@pytest.mark.slow
def test_smoke_config_renders_both_scales_and_validates(tmp_path):
    """configs/data/smoke.yaml (make demo): camera motion, a moving object, a glossy surface, an emitter, x1 and x2."""
    from pathlib import Path

    from rtdenoise.app.cli import main
    from rtdenoise.validate import validate_sequence

    init_mitsuba()
    config = Path(__file__).resolve().parents[1] / "configs" / "data" / "smoke.yaml"
    assert main(["render", str(config), "--out", str(tmp_path), "--no-progress"]) == 0
    for name, input_size in (("smoke_x1", (64, 64)), ("smoke_x2", (32, 32))):
        seq = Sequence(tmp_path / name)
        assert tuple(seq.meta.input_size) == input_size and tuple(seq.meta.output_size) == (64, 64)
        c = seq.meta.contents
        assert c.moving_camera and c.moving_objects and c.specular and c.emission
        assert seq.has_references() and seq.has("reshade")
        report = validate_sequence(tmp_path / name)
        assert report.ok, report.problems


def test_the_motion_lookup_convention_holds_on_an_independent_renderers_sequence(conformance_dir):
    """The lookup used above (pixel centre + jitter_t + motion - 0.5 - jitter_t-1) is checked on files this code did
    not write: in conformance/room_x1 static objects come back to their own position, the sphere (moving 0.3
    units per frame along -x) to position + (0.3, 0, 0)."""
    seq = Sequence(conformance_dir / "room_x1")
    w, h = seq.meta.input_size
    cur, prev = seq.frame(1), seq.frame(0)
    xy = (pixel_centres((w, h), cur.jitter, torch.float64) + cur.motion.double())[0].view(2, -1) - 0.5 - prev.jitter.double().view(2, 1)
    oid = cur.object_id[0, 0].view(-1)
    same = (taps(prev.object_id[0], xy)[:, 0] == oid.double()).all(0) & (cur.depth[0, 0].view(-1) > 0)
    offset = bilinear(prev.position[0], xy) - cur.position[0].double().view(3, -1)
    medians = {int(o): offset[:, same & (oid == o)].median(1).values for o in torch.unique(oid[same]).tolist()}
    moving = [o for o, m in medians.items() if (m - torch.tensor([0.3, 0, 0], dtype=torch.float64)).abs().max() < 1e-2]
    static = [o for o, m in medians.items() if m.abs().max() < 1e-3]
    assert len(moving) == 1 and len(static) == len(medians) - 1, medians


@pytest.mark.slow
def test_scales_of_one_scene_share_a_bit_identical_reference(tmp_path):
    """x1 and x2 of one scene differ only in their inputs; the x2 reference is copied from x1 and equals a fresh
    render of it."""
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.render import render_frame, render_jobs

    init_mitsuba()
    cfg = dict(family="smoke", frames=2, output_size=(24, 24), reference_spp=8, max_depth=3)
    jobs = [SequenceConfig(name="x1", scale=1, **cfg).job(), SequenceConfig(name="x2", scale=2, **cfg).job()]
    render_jobs(jobs, tmp_path, progress=False)
    a, b = Sequence(tmp_path / "x1"), Sequence(tmp_path / "x2")
    _, fresh = render_frame(jobs[1].source, 1, jobs[1].settings)
    for t in range(2):
        assert torch.equal(a.reference(t).color, b.reference(t).color)
    assert np.array_equal(b.reference(1, dtype=None).color[0].numpy(), fresh["color"])
