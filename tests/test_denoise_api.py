"""The denoise stage's contracts: params files, the CLI's output folder, reading only what the scene needs,
the shared reprojection convention, A-SVGF's gradients and its sparse per-pixel levels, upsampling."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise import METHODS, method as method_module
from rtdenoise.denoise.common.params import ParamsError
from rtdenoise.denoise.common.upsample import to_output_size
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.sequence import Sequence

CONF = Path(__file__).parent / "data" / "conformance"  # bundled copy of shared/conformance


pytestmark = pytest.mark.usefixtures("one_thread")


@pytest.fixture(scope="module")
def room():
    return Sequence(CONF / "room_x1")


@pytest.mark.parametrize("method", METHODS)
def test_params_yaml_round_trip(method, tmp_path):
    impl = method_module(method)
    p = impl.Params()
    first = impl.Params.knob_names()[0]
    p = dataclasses.replace(p, **{first: torch.tensor(float(getattr(p, first)) * 1.5)})
    path = tmp_path / "p.yaml"
    p.save_yaml(path)
    q = impl.Params.load_yaml(path)
    assert q.to_dict() == p.to_dict()


def test_params_file_errors_name_the_key(tmp_path):
    from rtdenoise.denoise.svgf import Params
    bad = tmp_path / "bad.yaml"
    bad.write_text("method: svgf\nparams: {sigma_q: 3}\n")
    with pytest.raises(ParamsError, match="sigma_q"):
        Params.load_yaml(bad)
    bad.write_text("method: svgf\nparams: {sigma_l: -1}\n")
    with pytest.raises(ParamsError, match=r"sigma_l = -1.0 is outside its range"):
        Params.load_yaml(bad)
    bad.write_text("method: relax\nparams: {}\n")
    with pytest.raises(ParamsError, match="not 'svgf'"):
        Params.load_yaml(bad)


def test_cli_writes_the_output_format(tmp_path):
    from rtdenoise.app.cli import main
    from rtdenoise.output import read_output, read_run
    from rtdenoise.denoise.svgf import Params
    pfile = tmp_path / "svgf.yaml"
    Params(levels=3).save_yaml(pfile)
    out = tmp_path / "out"
    rc = main(["denoise", str(CONF / "room_x2"), "--method", "svgf", "--params", str(pfile), "--out", str(out),
               "--preview"])
    assert rc == 0
    run = read_run(out)
    assert run["method"] == "svgf" and run["params"]["levels"] == 3
    assert len(run["timings"]["ms_per_frame"]) == 4 and min(run["timings"]["ms_per_frame"]) > 0
    for i in range(4):
        img = read_output(out, i, size=(64, 64))
        assert img.shape == (1, 3, 64, 64) and bool(torch.isfinite(img).all())
        assert (out / "preview" / f"{i:04d}.png").exists()
    assert json.loads((out / "run.json").read_text())["channels_read"]


def test_methods_read_only_what_the_scene_needs(room):
    """A diffuse-only, emission-free, static scene: ReLAX reads no specular, SVGF no emission, A-SVGF no
    reshade; ReLAX then keeps no specular history."""
    c = room.meta.contents.model_copy(update={"specular": False, "emission": False, "moving_objects": False,
                                              "moving_camera": False, "changing_lights": False})
    relax, svgf, asvgf = (method_module(m) for m in ("relax", "svgf", "asvgf"))
    r_names = relax.channels(c, room.channels)
    assert not {"specular", "specular_hitdist", "emission"} & set(r_names)
    assert "emission" not in svgf.channels(c, room.channels)
    assert "reshade" not in asvgf.channels(c, room.channels)
    assert "reshade" in asvgf.channels(room.meta.contents, room.channels)
    frames = [room.frame(i, channels=r_names) for i in range(2)]
    state, out = None, None
    for f in frames:
        out, state = relax.step(f, state, relax.Params())
    assert state.specular is None and bool(torch.isfinite(out).all())
    # colour - emission is the diffuse signal: with no emission loaded, energy is still the input's
    assert abs(float(out.mean() / frames[-1].color.mean()) - 1) < 0.1


@pytest.mark.parametrize("method", ["svgf", "asvgf", "relax"])
def test_single_frame_does_no_temporal_work(method, room):
    f = room.frame(0, channels=Denoiser(method).channels(room))
    _, state = method_module(method).step(f, None, method_module(method).Params())
    hist = state.history if hasattr(state, "history") else state.diffuse[:, 8:9]
    assert float(hist.max()) == 1.0


def test_reprojection_reads_the_previous_surface(room):
    """The shared convention: previous buffers read at centre + jitter_t + motion - 0.5 - jitter_t-1 give this
    pixel's surface: static objects' positions agree to < 1e-3 (median), the sphere's are 0.3 units to +x."""
    from rtdenoise.denoise.common.gbuffer import make_guide
    from rtdenoise.denoise.common.reproject import (PrevGeometry, ReprojectConfig, previous_coords, reproject)
    f0, f1 = room.frame(0), room.frame(1)
    g0, g1 = make_guide(f0, need_position=True), make_guide(f1, need_position=True)
    prev = PrevGeometry.of(g0, f0.jitter, f0.camera, lambda t: t)
    coords = previous_coords(f1.motion, f1.jitter, f0.jitter)
    got, conf = reproject(coords, g1, prev, f0.position, ReprojectConfig(fallback_3x3=False))
    ok = (conf[:, 0] > 0.5) & (g1.hit[:, 0] > 0)
    sphere = (f1.object_id[:, 0] == 3)  # the moving object (id 3 in this scene)
    err = (got - f1.position).norm(dim=1)
    static = ok & ~sphere
    assert float(static.float().mean()) > 0.5
    assert float(err[static].median()) < 1e-3
    moved = (got - f1.position)[:, 0][ok & sphere]
    assert moved.numel() > 20 and abs(float(moved.median()) - 0.3) < 0.02


def test_asvgf_lambda_marks_where_shading_changed(room):
    """lambda from ``reshade``: high where the re-shaded previous samples differ from the previous colour
    (the moving sphere and its shadow), near 0 where they are equal."""
    d = Denoiser("asvgf")
    names = d.channels(room)
    f0, f1 = room.frame(0, channels=names), room.frame(1, channels=names)
    _, s0 = d.step(f0, None)
    _, s1 = d.step(f1, s0)
    changed = ((f1.reshade - f0.color).abs().sum(1, keepdim=True) > 0.05).float()
    # lambda lives on the current grid; compare with the changed mask read where the history came from
    lam = s1.antilag
    near_change = torch.nn.functional.max_pool2d(changed, 15, stride=1, padding=7) > 0  # gradient a-trous reach
    assert float(lam[~near_change].mean()) < 0.05
    assert float(lam[changed > 0].mean()) > 0.3


def test_asvgf_sparse_levels_equal_dense_masked_levels(room):
    from rtdenoise.denoise.asvgf import Params
    from rtdenoise.denoise.asvgf.adaptive_atrous import dense_masked_level, sparse_level
    from rtdenoise.denoise.common.modulation import demodulate
    f = room.frame(1).to(dtype=torch.float64)
    p = Params()
    demod = demodulate(f, p.max_radiance, p.albedo_eps, specular_in_albedo=True)
    var = (demod.illumination.mean(1, keepdim=True) * 0.3) ** 2
    mask = (torch.rand_like(var, generator=torch.Generator().manual_seed(0)) > 0.4) & (demod.guide.hit > 0)
    active = torch.nonzero(mask.reshape(-1)).squeeze(1)
    for level in (0, 2):
        a, va = sparse_level(demod.illumination, var, demod.guide, p, level, active)
        b, vb = dense_masked_level(demod.illumination, var, demod.guide, p, level, mask)
        assert float((a - b).abs().max()) < 1e-9 and float((va - vb).abs().max()) < 1e-9


def test_asvgf_level_counts_span_one_to_five_and_skip_work(room):
    d = Denoiser("asvgf")
    state, stats = None, []
    for f in [room.frame(i, channels=d.channels(room)) for i in range(4)]:
        _, state = d.step(f, state)
        stats.append(state.stats)
    hit = room.frame(3, channels=["depth"]).depth > 0
    counts = state.level_count
    assert int(counts[hit].min()) >= 1 and int(counts[hit].max()) <= 5 and int(counts[~hit].max()) == 0
    done = sum(s["pixel_levels"] for s in stats)
    full = sum(s["full_pixel_levels"] for s in stats)
    assert done < full


def test_upsampling_is_jitter_aware():
    """A linear ramp sampled at jittered input positions comes back as the ramp at the output pixel centres."""
    jit = torch.tensor([[0.25, -0.3]])
    h, w, s = 12, 16, 2
    ys, xs = torch.meshgrid(torch.arange(h) + 0.5 + jit[0, 1], torch.arange(w) + 0.5 + jit[0, 0], indexing="ij")
    ramp = (0.1 * xs + 0.05 * ys + 1)[None, None].repeat(1, 3, 1, 1)
    up = to_output_size(ramp, (w * s, h * s), jit)
    oy, ox = torch.meshgrid((torch.arange(h * s) + 0.5) / s, (torch.arange(w * s) + 0.5) / s, indexing="ij")
    want = 0.1 * ox + 0.05 * oy + 1
    inner = (slice(4, -4), slice(4, -4))
    # PyTorch bicubic (a = -0.75) reproduces a ramp to ~2 % of a pixel, not exactly
    assert float((up[0, 0][inner] - want[inner]).abs().max()) < 0.02 * 0.1
    assert to_output_size(ramp, (w, h), jit) is ramp


def test_asvgf_fewer_levels_keep_energy(room):
    """With many pixels stopping early (target_noise 0.5: ~40 % of the pixel-levels skipped), the output mean
    stays within 2 % of fixed 5 levels: a stopped pixel is neither filtered nor read as a tap any more."""
    from rtdenoise.denoise.asvgf import Params
    means = {}
    for label, p in (("fixed", Params(adaptive_levels=False)), ("adaptive", Params(target_noise=0.5))):
        d = Denoiser("asvgf", p)
        means[label] = sum(float(o.mean()) for _, o, _ in d.run_sequence(room))
    assert abs(means["adaptive"] / means["fixed"] - 1) < 0.02, means
