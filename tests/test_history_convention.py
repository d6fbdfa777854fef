"""A static view under Halton jitter: every history is read at the pixel centre + motion, so it converges without
a rising blur (denoise/common/reproject.py; docs/DENOISERS.md "One history convention").

The input is a real Mitsuba render that is nearly exact per frame (512 paths through each jittered pixel centre,
direct light) of a static scene, over 32 frames whose jitter follows Halton(2, 3); the target is its reference (the
pixel-area average, 8192 paths per pixel over the pixel's box). Measured on the pixels whose 3x3 neighbourhood
shows the same object in every frame: at a silhouette each jittered sample sees one object or the other, and the
depth test rightly keeps their histories apart, so there no filter converges to the area average.
"""

from __future__ import annotations

import pytest
import torch
import torch.nn.functional as F

from rtdenoise.denoise import method as method_module
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.metrics import tonemap
from rtdenoise.sequence import Sequence

STATIC = {"params": {"speed": 0.0}, "output_size": (32, 32), "max_depth": 2}  # glossy_gallery: dolly at speed 0


@pytest.fixture(scope="module")
def static_view(render_sequence):
    """(sequence of 32 jittered near-exact frames, reference colour (1, 3, 32, 32), mask of stable pixels)."""
    seq = Sequence(render_sequence("glossy_gallery", frames=32, spp=512, reference_spp=0, **STATIC))
    ref = Sequence(render_sequence("glossy_gallery", frames=1, spp=1, reference_spp=8192, **STATIC)).reference(0)
    ids = torch.stack([seq.frame(i, channels=["object_id", "depth"]).object_id for i in range(len(seq))])
    same = (ids == ids[:1]).all(0).float()
    stable = (-F.max_pool2d(-same, 3, 1, 1) > 0.5) & (ids[0] >= 0)
    return seq, ref.color, stable.expand(-1, 3, -1, -1)


def _psnr(x, ref, mask):
    return float(10 * torch.log10(1 / ((tonemap(x) - tonemap(ref))[mask] ** 2).mean()))


def _high_frequency(x, mask):
    """Mean squared difference of the tonemapped image from its 3x3 box mean (what a blur removes)."""
    t = tonemap(x)
    return float(((t - F.avg_pool2d(F.pad(t, (1, 1, 1, 1), mode="replicate"), 3, 1))[mask] ** 2).mean())


@pytest.mark.parametrize("method", ["svgf", "asvgf", "relax"])
def test_a_static_jittered_view_converges_without_a_rising_blur(method, static_view, one_thread):
    seq, ref, stable = static_view
    assert float(stable.float().mean()) > 0.4  # the walls, the floor and the spheres' interiors
    with torch.no_grad():
        outs = [o for _, o, _ in Denoiser(method).run_sequence(seq)]
    # the ideal accumulator of these 32 samples per pixel reaches 45.9 dB here; read at the jittered sample
    # (history_at_sample) the filters stopped at 26.0-27.3 dB, at the centre they reach 39.1-40.6
    assert _psnr(outs[31], ref, stable) > 38.0
    # sharpness: the output's last 8 frames averaged keep the reference's high-frequency energy (at the
    # sample: 0.63-0.72 of it); one frame alone varies by +-20 % with the jittered sample it blends in
    late = _high_frequency(sum(outs[24:]) / 8, stable) / _high_frequency(ref, stable)
    assert 0.93 < late < 1.07, late
