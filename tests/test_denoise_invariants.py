"""Invariants and behaviour of every classical denoiser on the conformance renders (real inputs).

- constant illumination stays constant; an exact reference as input is left nearly unchanged (> 45 dB; the
  spatial-only cross-bilateral when the input is declared exact through ``spp``);
- a static scene converges to the accumulated mean; energy is kept (output mean tracks the input's);
- each method lowers the error of the noisy input on both conformance sequences.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch

from rtdenoise.denoise import METHODS
from rtdenoise.denoise.common.upsample import to_output_size
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.denoise.synthetic import crop, without_camera
from rtdenoise.sequence import Sequence

CONF = Path(__file__).parent / "data" / "conformance"  # bundled copy of shared/conformance


pytestmark = pytest.mark.usefixtures("one_thread")
TEMPORAL = [m for m in METHODS if m != "bilateral"]


def tonemapped(x):
    """x / (1 + x), then the sRGB encoding (the project's display metric space, rtdenoise.metrics)."""
    y = x.clamp_min(0) / (1 + x.clamp_min(0))
    return torch.where(y <= 0.0031308, 12.92 * y, 1.055 * y.clamp_min(1e-12) ** (1 / 2.4) - 0.055)


def psnr(x, ref):
    try:
        from rtdenoise.metrics import psnr as core_psnr
        return float(core_psnr(x, ref))
    except (ImportError, AttributeError):
        mse = float(((tonemapped(x) - tonemapped(ref)) ** 2).mean())
        return -10 * torch.log10(torch.tensor(mse + 1e-20)).item()


@pytest.fixture(scope="module")
def sequences():
    return {n: Sequence(CONF / n) for n in ("room_x1", "room_x2")}


@pytest.fixture(scope="module")
def runs(sequences):
    """Every method over both sequences once: {(seq, method): [outputs]}."""
    out = {}
    for name, seq in sequences.items():
        for m in METHODS:
            out[(name, m)] = [o for _, o, _ in Denoiser(m).run_sequence(seq)]
    return out


def frames_of(seq, method):
    d = Denoiser(method)
    names = d.channels(seq)
    frames = [seq.frame(i, channels=names) for i in range(len(seq))]
    for f in frames:
        f.extras.update(seq.frame_extras())
    return d, frames


def run(d, frames):
    with torch.no_grad():
        return d(frames)


def constant_illumination_frames(d, method, frames):
    """colour = 0.5 * (albedo [+ specular albedo]) on the real G-buffers (ReLAX: 0.5 x its own NRD factors per
    signal), emission 0: the illumination every method filters is 0.5 everywhere."""
    cf = []
    for f in frames:
        refl = f.albedo + (f.specular_albedo if d.settings.get("specular_in_albedo") and f.specular_albedo
                           is not None else 0)
        if method == "relax":  # ReLAX filters its own demodulated signals: make both constant
            from rtdenoise.denoise.relax.demodulate import demodulation_factors
            fd, fs = demodulation_factors(f.albedo, f.specular_albedo, f.roughness)
            g = dataclasses.replace(f, diffuse=0.5 * fd, specular=0.5 * fs, color=0.5 * (fd + fs))
        else:
            g = dataclasses.replace(f, color=0.5 * refl.clamp(1e-3, 1))
        hit = (f.depth > 0).float()
        g.color = g.color * hit + f.color * (1 - hit)
        if g.emission is not None:
            g.emission = torch.zeros_like(g.emission)
        cf.append(g)
    return cf


@pytest.mark.parametrize("method", METHODS)
def test_constant_illumination_stays_constant(method, sequences):
    """Without supersampled factors (the papers' remodulation): every output pixel is its input."""
    seq = sequences["room_x1"]
    d, frames = frames_of(seq, method)
    if method != "bilateral":
        d = Denoiser(method, d.impl.Params(supersample_factors=False))
    cf = constant_illumination_frames(d, method, frames)
    outs, _ = run(d, cf)
    for o, g in zip(outs, cf):
        rel = ((o - g.color).abs() / g.color.clamp_min(1e-3)).max()
        assert float(rel) < 1e-3, f"{method}: constant input changed by {float(rel):.2e} (relative)"


@pytest.mark.parametrize("method", TEMPORAL)
def test_constant_illumination_is_remodulated_with_the_supersampled_factors(method, sequences):
    """With supersampled factors (the default): the illumination stays exactly 0.5, remodulated with the factors the
    state carries (their average over the jittered frames), which move away from this frame's sample only where
    the factors alias (an albedo or silhouette edge), and then towards the reference's pixel-area average."""
    seq = sequences["room_x1"]
    d, frames = frames_of(seq, method)
    cf = constant_illumination_frames(d, method, frames)
    state, moved = None, 0.0
    with torch.no_grad():
        for g in cf:
            o, state = d.step(g, state)
            acc = state.factors[:, :-1].clamp_min(1e-3)
            groups = 2 if method == "relax" else 1  # ReLAX: diffuse + specular factor; emission (0) is not one
            expected = 0.5 * sum(acc[:, 3 * k: 3 * k + 3] for k in range(groups))
            hit = g.depth > 0
            expected = torch.where(hit, expected, g.color)
            rel = ((o - expected).abs() / expected.clamp_min(1e-3)).max()
            assert float(rel) < 1e-4, f"{method}: output / supersampled factors off by {float(rel):.2e} (relative)"
            moved = max(moved, float(((o - g.color).abs() / g.color.clamp_min(1e-3)).max()))
    assert moved > 0.05, f"{method}: the factors never differed from this frame's ({moved:.2e}): not supersampled?"


@pytest.mark.parametrize("method", TEMPORAL)
def test_exact_reference_input_is_left_nearly_unchanged(method, sequences):
    """The 256-spp reference of frame 0 fed as the colour of a static view (its own G-buffers, 60 frames): once
    the history is long, the output is the input above 45 dB.

    The first frames are blurred by design (one frame cannot tell signal from noise: SVGF's 7x7 spatial variance,
    ReLAX's history fix), and the steady state must forget them. Every method at its defaults. The spatial-only
    cross-bilateral is the next test. Not met, so not tested: ReLAX with NRD's pre-pass turned on (off by
    default; it has no luminance weight and blurs clean input every frame: 36 dB at 30 / 50 px height-scaled,
    26 dB unscaled).
    """
    seq = sequences["room_x1"]
    d, frames = frames_of(seq, method)
    ref = seq.reference(0, channels=("color", "diffuse", "specular"))
    f0 = dataclasses.replace(frames[0], color=ref.color, motion=torch.zeros_like(frames[0].motion),
                             diffuse=None if frames[0].diffuse is None else ref.diffuse,
                             specular=None if frames[0].specular is None else ref.specular,
                             reshade=None if frames[0].reshade is None else ref.color)
    f0.extras = {}
    outs, _ = run(d, [dataclasses.replace(f0, index=i) for i in range(60)])
    first, last = psnr(outs[0], f0.color), psnr(outs[-1], f0.color)
    assert last > 45, f"{method}: {last:.1f} dB after 60 frames (first frame {first:.1f} dB)"


def exact_reference_frame(seq, frames):
    ref = seq.reference(0, channels=("color",))
    f0 = dataclasses.replace(frames[0], color=ref.color)  # the bilateral reads no motion: one frame
    f0.extras = {}
    return f0


def test_exact_reference_input_is_left_nearly_unchanged_by_the_bilateral_when_declared_exact(sequences):
    """A spatial filter cannot tell a clean image from noise; the cross-bilateral is told by the declared sample
    count (sequence.json ``spp``): it keeps spp / (spp + noise_to_bias) of its input. The 256-spp reference
    declared exact (10^6 spp) comes out as it went in (> 45 dB); declared at its true 256 spp the blend still
    pulls it 28 % toward the blur (about 42 dB: on renders that pull removes noise, docs/DENOISERS.md); at 1 spp
    it is the plain blur (the real-time case, about 32 dB). The change falls as the declared count grows."""
    seq = sequences["room_x1"]
    d, frames = frames_of(seq, "bilateral")
    f0 = exact_reference_frame(seq, frames)
    got = {}
    for spp in (1, 16, 256, 10**6):
        o, _ = run(d, [dataclasses.replace(f0, extras={"spp": spp})])
        got[spp] = psnr(o[0], f0.color)
    assert got[10**6] > 45, f"declared exact: {got[10**6]:.1f} dB"
    assert got[1] < got[16] < got[256] < got[10**6], f"PSNR vs its input by declared spp: {got}"
    plain, _ = run(Denoiser("bilateral", d.impl.Params(noise_to_bias=1e6)), [f0])
    assert abs(got[1] - psnr(plain[0], f0.color)) < 0.3, "at 1 spp the blend is not the plain blur"


@pytest.mark.parametrize("method", TEMPORAL)
def test_static_scene_converges_to_the_accumulated_mean(method, sequences):
    """A static view of real geometry (a crop of frame 0), fresh noise each frame: a per-pixel uniform(0, 2) gain
    (mean 1) on the 256-spp reference colour (and its diffuse/specular split). ``reshade`` is the previous frame's colour, as a re-shade of an unchanged scene
    is. After 200 frames the output's mean is the accumulated mean's, and it is much closer to it than one frame.
    """
    seq = sequences["room_x1"]
    d, frames = frames_of(seq, method)
    ref = seq.reference(0, channels=("color", "diffuse", "specular"))
    clean = dataclasses.replace(frames[0], color=ref.color,
                                diffuse=None if frames[0].diffuse is None else ref.diffuse,
                                specular=None if frames[0].specular is None else ref.specular)
    base = without_camera(crop(clean, 20, 26, 16, 12))  # a crop's pixel grid no longer fits the camera
    base.motion = torch.zeros_like(base.motion)
    base.extras = {}
    g = torch.Generator().manual_seed(0)
    acc = torch.zeros_like(base.color)
    state, n, prev = None, 200, base.color
    with torch.no_grad():
        for t in range(n):
            gain = 2 * torch.rand(1, 1, *base.color.shape[-2:], generator=g)
            f = dataclasses.replace(base, index=t, **{k: getattr(base, k) * gain for k in
                                                      ("color", "diffuse", "specular") if getattr(base, k) is not None})
            if f.reshade is not None:
                f.reshade = prev
            prev = f.color
            acc = acc + f.color
            out, state = d.step(f, state)
    mean = acc / n
    hit = (base.depth > 0).float()
    ratio = float((out * hit).sum() / (mean * hit).sum())
    # NRD's history clamp pulls local maxima (highlights) toward the fast history's box: measured 3.3 % darker
    # here for ReLAX, under 3 % with the box opened to 10 sigma
    tol = 0.05 if method == "relax" else 0.03
    assert abs(ratio - 1) < tol, f"{method}: converged output / accumulated mean = {ratio:.3f}"
    gain_db = psnr(out, mean) - psnr(f.color, mean)
    assert gain_db > 6, f"{method}: converged output only {gain_db:.1f} dB closer to the mean than one frame"


@pytest.mark.parametrize("seq_name", ["room_x1", "room_x2"])
@pytest.mark.parametrize("method", METHODS)
def test_each_method_lowers_error_of_the_noisy_input(method, seq_name, sequences, runs):
    seq = sequences[seq_name]
    gains = []
    for i, out in enumerate(runs[(seq_name, method)]):
        f = seq.frame(i, channels=["color"])
        noisy = to_output_size(f.color, tuple(seq.meta.output_size), f.jitter)
        ref = seq.reference(i).color
        gains.append(psnr(out, ref) - psnr(noisy, ref))
    assert min(gains) > 4.0, f"{method} on {seq_name}: PSNR gain per frame {gains}"


@pytest.mark.parametrize("seq_name", ["room_x1", "room_x2"])
@pytest.mark.parametrize("method", METHODS)
def test_energy_is_conserved(method, seq_name, sequences, runs):
    """Over the sequence, output mean / reference mean is within 4 % (x1) of the noisy input's own ratio (the
    denoisers seen in public came out 10-60 % darker, docs/DENOISERS.md "Deviations"). Per frame a temporal filter mixes in
    earlier frames, so the sequence total is the quantity that must be kept. x2 allows 5 %: the jitter-aware
    upsampling shifts content by up to half an input pixel across the border (+1-2 % measured here)."""
    seq = sequences[seq_name]
    outs = runs[(seq_name, method)]
    out_sum = sum(float(o.mean()) for o in outs)
    ref_sum = sum(float(seq.reference(i).color.mean()) for i in range(len(outs)))
    noisy_sum = sum(float(seq.frame(i, channels=["color"]).color.mean()) for i in range(len(outs)))
    r_out, r_in = out_sum / ref_sum, noisy_sum / ref_sum
    assert abs(r_out - r_in) < (0.05 if seq_name == "room_x2" else 0.04), (
        f"{method} {seq_name}: output/ref {r_out:.3f}, noisy/ref {r_in:.3f}")
