"""A-SVGF's temporal gradients from forward-projected samples (``gradient_samples``, Schied et al. 2018; Q2RTX), on
tiny real renders: a surface point re-shaded from the current camera with the previous random numbers changes only
where its shading changed. Motion is reprojection's job, so a rigidly moving diffuse object keeps its history; a
highlight that slides over a static sphere under an orbiting camera, and a light switching on, do not. Each test
also states what ``reshade`` (the previous frame's rays re-shaded) gives on the same render."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from rtdenoise.denoise import method as method_module
from rtdenoise.exr import read_exr, write_exr
from rtdenoise.motion import previous_pixel
from rtdenoise.sequence import Sequence
from rtdenoise.validate import validate_sequence

pytestmark = pytest.mark.usefixtures("one_thread")

FRAMES = 3


@pytest.fixture(scope="module")
def render(tmp_path_factory):
    """Factory: render one tiny sequence with ``reshade`` and ``gradient_samples`` (once per module per name)."""
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.mitsuba_env import init_mitsuba
    from rtdenoise.data_gen.render import render_jobs

    init_mitsuba()
    root = tmp_path_factory.mktemp("forward_gradients")
    done: dict[str, Path] = {}

    def make(name: str, **cfg) -> Path:
        if name not in done:
            opts = {"frames": FRAMES, "spp": 1, "max_depth": 4, "reshade": True, "gradient_samples": True, "seed": 0,
                    **cfg}
            render_jobs([SequenceConfig(name=name, **opts).job()], root, progress=False)
            done[name] = root / name
        return done[name]

    return make


def lambdas(folder: Path, forward: bool) -> list[np.ndarray]:
    """A-SVGF's lambda (H, W) of frames 1.. with the forward-projected gradients or with ``reshade``."""
    seq = Sequence(folder)
    impl = method_module("asvgf")
    params = impl.Params(forward_gradients=forward)
    state, out = None, []
    for i in range(len(seq)):
        _, state = impl.step(seq.frame(i), state, params)
        if i > 0:
            out.append(state.antilag[0, 0].numpy())
    return out


def object_ids(folder: Path, i: int) -> np.ndarray:
    return Sequence(folder).frame(i, ["object_id"]).object_id[0, 0].numpy().astype(int)


def ids_of(folder: Path, *names: str) -> list[int]:
    """Object ids (1-based in the scene's object order, as render writes them) of the named objects."""
    objects = Sequence(folder).meta.scene["objects"]
    return [objects.index(n) + 1 for n in names]


def dilate(mask: np.ndarray, px: int) -> np.ndarray:
    t = torch.from_numpy(mask.astype(np.float32))[None, None]
    return F.max_pool2d(t, 2 * px + 1, 1, px)[0, 0].numpy() > 0.5


# ------------------------------------------------------------------------------------------ the samples themselves
def test_gradient_samples_replay_the_previous_random_numbers(render):
    """A static view of a static scene: every re-shaded sample equals the previous one (same surface point, same
    streams), one per 3x3 stratum that shows a surface."""
    folder = render("static", family="light_switch", params={"switch_at": 10, "shake": 0.0}, output_size=(33, 33),
                    reference_spp=0)
    seq = Sequence(folder)
    for i in range(1, len(seq)):
        g = seq.frame(i, ["gradient_samples"]).gradient_samples[0].numpy()
        valid = g[2] > 0
        strata = (33 // 3) ** 2
        assert valid.sum() >= 0.9 * strata  # the room fills the frame: nearly every stratum lands a sample
        # the ray through the re-projected point differs from the original in the last bits (float32 hit points)
        np.testing.assert_allclose(g[0][valid], g[1][valid], rtol=1e-4, atol=1e-6)
    assert not (seq.frame(0, ["gradient_samples"]).gradient_samples[0, 2] > 0).any()  # frame 0 has no previous


def test_gradient_samples_are_the_same_whether_the_previous_frame_is_read_or_rendered(render):
    """The render loop reads frame t-1's buffers from its file; rendering frame t alone renders them again: the
    channel is bit-identical (resume and shards stay exact)."""
    from rtdenoise.data_gen.config import SequenceConfig

    folder = render("static", family="light_switch", params={"switch_at": 10, "shake": 0.0}, output_size=(33, 33),
                    reference_spp=0)
    cfg = SequenceConfig(name="static", family="light_switch", params={"switch_at": 10, "shake": 0.0}, frames=FRAMES,
                         output_size=(33, 33), reference_spp=0, max_depth=4, reshade=True, gradient_samples=True)
    from rtdenoise.data_gen.render import render_frame

    job = cfg.job()
    channels, _ = render_frame(job.source, 2, job.settings, with_reference=False)
    on_disk = read_exr(folder / "input" / "0002.exr", ["gradient_samples"])["gradient_samples"]
    np.testing.assert_array_equal(channels["gradient_samples"], on_disk)


def test_without_gradient_samples_a_job_records_its_config_as_before_the_key():
    """Folders rendered before ``gradient_samples`` existed record no such key; a config that leaves it off records
    the same, so those folders resume instead of being refused as another render."""
    from rtdenoise.data_gen.config import SequenceConfig

    base = {"name": "s", "family": "smoke", "frames": 2, "output_size": (16, 16)}
    assert "gradient_samples" not in SequenceConfig(**base).job().description["config"]
    assert SequenceConfig(**base, gradient_samples=True).job().description["config"]["gradient_samples"] is True


def test_validate_checks_the_gradient_samples(render, tmp_path):
    import shutil

    folder = render("static", family="light_switch", params={"switch_at": 10, "shake": 0.0}, output_size=(33, 33),
                    reference_spp=0)
    assert validate_sequence(folder, check_references=False).ok
    broken = tmp_path / "broken"
    shutil.copytree(folder, broken)
    path = broken / "input" / "0001.exr"
    ch = read_exr(path, Sequence(folder).meta.channels)
    g = ch["gradient_samples"].copy()
    g[2, 0, 0:2] = 1.0  # two samples in the top-left stratum
    g[0, 5, 5] = 0.3  # a value where no sample landed (if none did)
    g[2, 5, 5] = 0.0
    write_exr(path, {**ch, "gradient_samples": g})
    problems = " ".join(validate_sequence(broken, check_references=False).problems)
    assert "gradient_samples" in problems and "stratum" in problems


# -------------------------------------------------------------------------------------- lambda on the three cases
def test_rigid_diffuse_motion_under_fixed_light_keeps_lambda_below_0_05(render):
    """The disocclusion family's diffuse occluder moves sideways 0.1 per frame (and turns 3 degrees) under the fixed
    ceiling light, seen by a static camera. Direct light only (max_depth 2): the object's own shading is what the
    gradient sees; with indirect light the 1-spp indirect paths of a moving object decorrelate (docs/DENOISERS.md).
    ``reshade`` re-shades the previous *rays*, which now hit the wall behind: lambda well above 0.2 there."""
    folder = render("rigid", family="disocclusion", params={"speed": 0.1, "shake": 0.0}, output_size=(96, 96),
                    reference_spp=0, max_depth=2)
    (occluder,) = ids_of(folder, "occluder")
    fwd, re = lambdas(folder, True), lambdas(folder, False)
    for i, (lf, lr) in enumerate(zip(fwd, re), start=1):
        on = object_ids(folder, i) == occluder
        assert on.sum() > 150
        assert lf[on].mean() < 0.05, (i, lf[on].mean())
        assert lr[on].mean() > 0.2, (i, lr[on].mean())


def test_orbit_over_static_glossy_spheres_sees_the_moving_highlight(render):
    """glossy_gallery (spheres of roughness 0.02-0.6 before diffuse walls, nothing moving) under a camera orbiting
    4 degrees per frame. Where the reference shading of a sphere's surface point changes between the frames (its
    highlight moves), lambda > 0.2; on the diffuse walls, outside the reach of the spheres' strata (the 3x3 lambda
    dilation), lambda < 0.05. ``reshade``: the previous rays in an unchanged scene, lambda 0 everywhere."""
    folder = render("orbit", family="glossy_gallery", params={"speed": 0.0}, output_size=(64, 64), reference_spp=64,
                    camera={"path": "orbit", "origin": [0, 1.1, 4.5], "target": [0, 0.6, 0], "fov_x": 50, "speed": 4.0})
    seq = Sequence(folder)
    spheres = ids_of(folder, "sphere0", "sphere1", "sphere2", "sphere3")
    walls = ids_of(folder, "floor", "ceiling", "back", "left", "right")
    fwd, re = lambdas(folder, True), lambdas(folder, False)
    lum = [seq.reference(i).color[0].numpy().T @ np.array([0.2126, 0.7152, 0.0722]) for i in range(len(seq))]
    for i in range(1, len(seq)):
        oid, oid_prev = object_ids(folder, i), object_ids(folder, i - 1)
        m = seq.frame(i, ["motion"]).motion[0].numpy()
        px, py, inside = previous_pixel(m)
        now, before = lum[i].T, lum[i - 1].T[py, px]
        sphere = np.isin(oid, spheres) & inside & (oid_prev[py, px] == oid)
        moved = sphere & (np.abs(now - before) > 0.5 * np.maximum(now, before))
        assert moved.sum() >= 10, moved.sum()
        assert fwd[i - 1][moved].mean() > 0.2, fwd[i - 1][moved].mean()
        far_walls = np.isin(oid, walls) & ~dilate(np.isin(oid, spheres), 6)
        assert far_walls.sum() > 0.3 * oid.size
        assert fwd[i - 1][far_walls].mean() < 0.05, fwd[i - 1][far_walls].mean()
        assert re[i - 1].max() == 0.0


def test_a_light_switching_on_gives_lambda_near_1_on_the_lit_region(render):
    """light_switch with a static camera: at frame 2 the ceiling light goes off and the side light on. Where the
    reference is at least twice as bright as before (the side light's region), lambda is near 1 at that frame; the
    frame before, with nothing changed, lambda is 0."""
    folder = render("switch", family="light_switch", params={"switch_at": 2, "shake": 0.0}, output_size=(48, 48),
                    reference_spp=32)
    seq = Sequence(folder)
    fwd, re = lambdas(folder, True), lambdas(folder, False)
    luma = np.array([0.2126, 0.7152, 0.0722])
    before, now = (np.einsum("c,chw->hw", luma, seq.reference(i).color[0].numpy()) for i in (1, 2))
    lit = (now > 2 * before + 0.01) & (object_ids(folder, 2) > 0)
    assert lit.sum() > 100
    assert fwd[0].max() < 1e-4  # frame 1: nothing changed (float32 differences of the re-projected rays)
    assert fwd[1][lit].mean() > 0.9, fwd[1][lit].mean()
    assert re[1][lit].mean() > 0.9, re[1][lit].mean()
