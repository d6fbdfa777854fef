"""The held-out test families and the random_v2 training generator: they render through the real loop, pass
validate, hold no NaN/Inf, reproject static geometry, read textured roughness per pixel, write the documented
motion at a camera cut, and random_v2 is a deterministic function of its seed. Plus the split configs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from rtdenoise.camera import pixel_centres, project
from rtdenoise.data_gen.mitsuba_env import init_mitsuba
from rtdenoise.sequence import SCALES, Sequence

from test_data_gen_sequences import bilinear, taps

REPO = Path(__file__).resolve().parents[1]
HELDOUT = ["fence", "rolling_ball", "sky_exterior", "light_corridor", "glass_shelf", "camera_cut"]
RANDOM_V2_SEEDS = [20002]  # an exterior: textured ground, sky envmap, sun (its cut is at frame 7, after FRAMES)
SIZE = (64, 64)
FRAMES = 2


@pytest.fixture(scope="module")
def split_renders(tmp_path_factory):
    """{name: (sequence folder, SceneSpec)}: every held-out family and a random_v2 seed, 64x64, 2 frames, 1-spp
    references (a reference of another sample count than the input costs a kernel compile per frame)."""
    init_mitsuba()
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.render import render_jobs

    out = tmp_path_factory.mktemp("splits")
    cfg = dict(frames=FRAMES, output_size=SIZE, reference_spp=1, reshade=True, max_depth=3)
    jobs = [SequenceConfig(name=f, family=f, seed=9000, **cfg).job() for f in HELDOUT if f != "camera_cut"]
    # the cut at frame 1: the frame pair (0, 1) spans it
    jobs.append(SequenceConfig(name="camera_cut", family="camera_cut", seed=9000, params={"cut_at": 1}, **cfg).job())
    jobs += [SequenceConfig(name=f"random_v2_{s}", family="random_v2", seed=s, **cfg).job() for s in RANDOM_V2_SEEDS]
    render_jobs(jobs, out, progress=False)
    return {j.name: (out / j.name, j.source) for j in jobs}


def test_every_new_family_validates_and_holds_no_nan_or_inf(split_renders):
    from rtdenoise.exr import exr_info, read_exr
    from rtdenoise.validate import validate_sequence

    for name, (folder, _) in split_renders.items():
        report = validate_sequence(folder)
        assert report.ok, f"{name}: {report.problems}"
        assert not report.warnings, f"{name}: {report.warnings}"
        for path in sorted(folder.glob("*/*.exr")):
            channels = sorted({c.rsplit(".", 1)[0] for c in exr_info(path)[1]})
            for ch, a in read_exr(path, channels).items():
                assert np.isfinite(a).all(), f"{path}: {ch} holds NaN/Inf"


def test_contents_of_the_new_families(split_renders):
    c = {n: Sequence(p).meta.contents for n, (p, _) in split_renders.items()}
    assert all(x.moving_camera and x.specular for x in c.values())
    assert c["rolling_ball"].moving_objects and c["sky_exterior"].moving_objects
    sky = Sequence(split_renders["sky_exterior"][0]).frame(1)
    miss = sky.depth[0, 0] == 0
    assert miss.float().mean() > 0.1 and (sky.color[0][:, miss] > 0).all()  # the envmap is seen where rays escape


@pytest.mark.parametrize("name", [n for n in HELDOUT if n != "camera_cut"] + [f"random_v2_{s}" for s in RANDOM_V2_SEEDS])
def test_motion_of_static_geometry_reprojects_onto_its_previous_position(split_renders, name):
    """As tests/test_data_gen_sequences.py, for the static objects: the previous frame's position looked up at
    pixel + motion equals the point itself on >= 99 % of the pixels seen in both frames (same object on all four
    taps, one smooth surface, not occluded), within 5 % of the four taps' spread (~0.07 px). In units of the local
    pixel footprint, because these scenes hold long grazing floors where the bilinear interpolation of positions
    (not the motion) errs by 1e-3 of the depth at 64x64; a wrong motion (a sign, a missing jitter) is >= 0.25 px."""
    folder, scene = split_renders[name]
    seq = Sequence(folder)
    w, h = seq.meta.input_size
    static = {i + 1 for i in range(len(scene.object_names()))
              if all(np.array_equal(scene.transform(i + 1, 0), scene.transform(i + 1, t)) for t in range(FRAMES))}
    for t in range(1, FRAMES):
        cur, prev = seq.frame(t), seq.frame(t - 1)
        p = cur.position[0].double().view(3, -1)
        oid = cur.object_id[0, 0].view(-1).long()
        hit = (cur.depth[0, 0].view(-1) > 0) & torch.tensor([int(o) in static for o in oid])
        xy = (pixel_centres((w, h), cur.jitter, torch.float64) + cur.motion.double())[0].view(2, -1) - 0.5 - prev.jitter.double().view(2, 1)
        inside = (xy[0] >= 0) & (xy[0] <= w - 1) & (xy[1] >= 0) & (xy[1] <= h - 1)
        same_object = (taps(prev.object_id[0], xy)[:, 0] == oid.double()).all(0)
        tap_normals = taps(prev.normal[0].double(), xy)
        smooth = (tap_normals * tap_normals[:1]).sum(1).min(0).values > 0.95
        cam = seq.camera(t - 1)
        _, z_prev = project(p.view(1, 3, 1, -1), cam.to_world, cam.fov_x, (w, h))
        z_prev = z_prev.view(-1)
        depth_prev = bilinear(prev.depth[0], xy)[0]
        visible = hit & inside & same_object & smooth & ((depth_prev - z_prev).abs() < 0.01 * z_prev.abs())
        tap_positions = taps(prev.position[0].double(), xy)
        spread = (tap_positions - tap_positions[:1]).norm(dim=1).max(0).values
        err = ((bilinear(prev.position[0], xy) - p).norm(dim=0) / spread.clamp_min(1e-9))[visible]
        assert visible.sum() > 0.2 * w * h, f"{name} t={t}: only {int(visible.sum())} static pixels seen in both frames"
        frac = (err < 0.05).double().mean().item()
        assert frac >= 0.99, f"{name} t={t}: {frac:.4f} within tolerance (median error {err.median():.2e} of the tap spread)"


def test_cut_frame_motion_is_the_previous_camera_projection_or_off_screen(split_renders):
    """At a cut, motion = the point projected with the previous (unrelated) camera minus pixel_centre + jitter;
    points behind that camera (view z <= 0) get exactly (-2 W, -2 H): off-screen from every pixel."""
    folder, scene = split_renders["camera_cut"]
    seq = Sequence(folder)
    assert seq.meta.scene["params"]["cuts"] == [1]
    w, h = seq.meta.input_size
    f = seq.frame(1)
    hit = f.depth[0, 0].view(-1) > 0
    oid = f.object_id[0, 0].view(-1).long()
    p = f.position[0].double().view(3, -1)
    p_prev = p.clone()
    for o in torch.unique(oid[hit]).tolist():
        m = torch.from_numpy(scene.transform(o, 0) @ np.linalg.inv(scene.transform(o, 1)))
        sel = hit & (oid == o)
        p_prev[:, sel] = m[:3, :3] @ p[:, sel] + m[:3, 3:4]
    cam = seq.camera(0)
    px, z = project(p_prev.view(1, 3, 1, -1), cam.to_world, cam.fov_x, (w, h))
    px, z = px.view(2, -1), z.view(-1)
    here = pixel_centres((w, h), f.jitter, torch.float64)[0].view(2, -1)
    motion = f.motion[0].double().view(2, -1)
    behind, ahead = hit & (z <= 0), hit & (z > 0)
    assert behind.float().mean() > 0.2 and ahead.float().mean() > 0.05  # both cases occur in this cut
    assert (motion[:, behind] == torch.tensor([[-2.0 * w], [-2.0 * h]], dtype=torch.float64)).all()
    expected = px[:, ahead] - here[:, ahead]
    assert ((motion[:, ahead] - expected).abs() / (1 + expected.abs())).max() < 1e-4


def test_textured_roughness_reaches_the_gbuffer_per_pixel():
    """A rough conductor whose alpha is a 2-texel bitmap (nearest filtering): roughness 0.2 on one half of the
    panel, 0.7 on the other, by the texel its uv falls in (u = (x_local + 1) / 2); specular_albedo follows it."""
    init_mitsuba()
    from rtdenoise.data_gen.animation import CameraPath, scale
    from rtdenoise.data_gen.render import render_frame
    from rtdenoise.data_gen.scenes import SceneObject, SceneSpec
    from rtdenoise.data_gen.settings import RenderSettings

    alpha = np.array([[[0.2**2], [0.7**2]]], np.float32)  # (H=1, W=2, 1)
    bsdf = {"type": "roughconductor", "material": "Al", "distribution": "ggx",
            "alpha": {"type": "bitmap", "data": alpha, "raw": True, "filter_type": "nearest"}}
    panel = SceneObject("panel", "rectangle", scale((1.5, 1.5, 1.0)), bsdf)
    light = SceneObject("light", "rectangle", np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 3.0], [0, 0, 0, 1.0]]) @ scale((0.5, 0.5, 1)),
                        {"type": "diffuse"}, radiance=(5.0, 5.0, 5.0))
    spec = SceneSpec("textured", [panel, light], CameraPath("static", origin=(0, 0, 2.5), target=(0, 0, 0), fov_x=60))
    channels, _ = render_frame(spec, 0, RenderSettings(frames=1, output_size=(32, 32), reference_spp=0))
    on_panel = channels["object_id"][0] == 1
    x_local = channels["position"][0] / 1.5
    u = (x_local + 1) / 2
    expected = np.where(u < 0.5, 0.2, 0.7)
    away_from_seam = on_panel & (np.abs(u - 0.5) > 0.05)
    assert away_from_seam.sum() > 300
    assert np.abs(channels["roughness"][0][away_from_seam] - expected[away_from_seam]).max() < 1e-6
    sa = channels["specular_albedo"][0]
    assert sa[away_from_seam & (u < 0.5)].mean() > sa[away_from_seam & (u > 0.5)].mean() + 0.02


def test_random_v2_is_a_deterministic_function_of_its_seed():
    init_mitsuba()
    from rtdenoise.data_gen.render import render_frame
    from rtdenoise.data_gen.scenes import make_scene
    from rtdenoise.data_gen.settings import RenderSettings, TracerParams

    def frame(seed):
        st = RenderSettings(frames=2, output_size=(24, 24), reference_spp=1, seed=seed, tracer=TracerParams(3, 5))
        return render_frame(make_scene("random_v2", seed), 1, st)

    (a, ra), (b, rb), (c, _) = frame(20001), frame(20001), frame(20003)
    assert all(np.array_equal(a[k], b[k]) for k in a) and np.array_equal(ra["color"], rb["color"])
    assert not np.array_equal(a["albedo"], c["albedo"]) and not np.array_equal(a["color"], c["color"])


def test_random_v2_draws_every_ingredient_over_many_seeds():
    """Over 150 seeds: rooms and exteriors, every material kind, textured albedo and roughness, tiny bright lights,
    moving and switching lights, fast turns, cuts, envmaps. (Scene specs only: no rendering.)"""
    from rtdenoise.data_gen.animation import CameraCuts
    from rtdenoise.data_gen.scenes import make_scene

    seen: set[str] = set()
    for seed in range(150):
        s = make_scene("random_v2", seed)
        seen.add(s.params["setting"])
        seen |= {"envmap"} if s.envmap is not None else set()
        shots = s.camera.shots if isinstance(s.camera, CameraCuts) else (s.camera,)
        seen |= {"cut"} if isinstance(s.camera, CameraCuts) else set()
        seen |= {"fast_turn" for c in shots if c.kind == "pan" and abs(c.speed) >= 4}
        for o in s.objects:
            b = o.bsdf
            seen.add(b["type"])
            for k in ("reflectance", "diffuse_reflectance", "alpha"):
                if isinstance(b.get(k), dict) and b[k]["type"] == "bitmap":
                    seen.add(f"bitmap_{k}")
            if o.radiance is not None:
                r = float(np.linalg.norm(o.placement[:3, 0]))
                seen |= {"tiny_light"} if o.shape == "sphere" and r < 0.02 and max(o.radiance) > 1000 else set()
                seen |= {"moving_light"} if not o.motion.static else set()
                seen |= {"switching_light"} if o.light.changes(16) else set()
    need = {"room", "exterior", "envmap", "cut", "fast_turn", "diffuse", "roughplastic", "roughconductor", "conductor",
            "dielectric", "roughdielectric", "bitmap_reflectance", "bitmap_diffuse_reflectance", "bitmap_alpha",
            "tiny_light", "moving_light", "switching_light"}
    assert need <= seen, sorted(need - seen)


def _configs():
    """Every shipped data config's sequences; a real-scene config whose scene files (data, docs/DATA.md) are not
    here is refused naming them and left out."""
    from rtdenoise.data_gen.config import load_config
    from rtdenoise.errors import ConfigError

    out = {}
    for p in sorted((REPO / "configs" / "data").glob("*.yaml")):
        try:
            out[p.stem] = load_config(p).sequences
        except ConfigError as e:
            assert "no such file" in str(e) and "data/scenes/" in str(e), e
    return out


def test_test_split_is_held_out_from_every_other_config():
    cfgs = _configs()
    test = cfgs["test"]
    assert {s.family for s in test} == set(HELDOUT)
    assert all(s.frames == 16 and tuple(s.output_size) == (128, 128) and s.spp == 1 and s.reference_spp == 512
               and s.reshade and s.max_depth == 5 for s in test)
    assert {s.scale for s in test} == {1.0, 2.0}
    others = [s for name, seqs in cfgs.items() if name != "test" for s in seqs]
    assert not {s.family for s in others} & set(HELDOUT), "a held-out family appears in another config"
    assert not {s.seed for s in test} & {s.seed for s in others}


def test_random_training_configs_cover_every_scale_with_disjoint_seeds():
    cfgs = _configs()
    held = {s.seed for name in ("val", "val96", "test") for s in cfgs[name]}
    for name, min_frames in (("train_random", 2000), ("train_random_small", 200)):
        seqs = cfgs[name]
        assert sum(s.frames for s in seqs) >= min_frames
        assert {s.family for s in seqs} == {"random_v2"} and {s.scale for s in seqs} == set(SCALES)
        assert all(8 <= s.frames <= 16 and tuple(s.output_size) == (128, 128) and s.reference_spp >= 256 and s.reshade
                   for s in seqs)
        assert not {s.seed for s in seqs} & held
    assert not {s.seed for s in cfgs["train_random"]} & {s.seed for s in cfgs["train_random_small"]}
