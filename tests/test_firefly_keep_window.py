"""The firefly clamp's kept excess (``firefly_keep_window``; docs/DENOISERS.md "Firefly clamp"): a sample cut by at
most the window x its bound keeps its excess, spread over the surface pixels of its 7x7 box, so a refracted
caustic's rare bright samples keep their light; 1e6 fireflies are still dropped (tests/test_denoise_stability.py
``test_fireflies_stay_local``)."""

from __future__ import annotations

import pytest
import torch

from rtdenoise.denoise.common.firefly import clamp_fireflies, spread_excess
from rtdenoise.app.methods import run_method
from rtdenoise.evaluate import evaluate_frames
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")


def test_spread_excess_keeps_the_sum_over_the_surfaces():
    g = torch.Generator().manual_seed(0)
    excess = torch.rand(2, 3, 17, 23, generator=g)
    hit = (torch.rand(2, 1, 17, 23, generator=g) > 0.3).float()
    out = spread_excess(excess, hit, 3)
    assert torch.allclose(out.sum((1, 2, 3)), (excess * hit).sum((1, 2, 3)), rtol=1e-5)
    assert float((out * (1 - hit)).abs().max()) == 0.0


def test_a_moderate_spike_keeps_its_light_and_a_firefly_does_not():
    x, hit = torch.ones(1, 3, 15, 15), torch.ones(1, 1, 15, 15)
    x[..., 7, 7] = 20.0  # 8x its bound (ratio 2.5 x neighbours 1)
    kept = clamp_fireflies(x, hit, 2.5, keep_window=16.0)
    assert float(kept.sum()) == pytest.approx(float(x.sum()), rel=1e-5)
    assert float(kept[0, 0, 7, 7]) < 3.0  # the spike itself is cut to near its bound, the rest spread
    x[..., 7, 7] = 1e6
    dropped = clamp_fireflies(x, hit, 2.5, keep_window=16.0)
    assert float(dropped.sum()) == pytest.approx(float(clamp_fireflies(x, hit, 2.5).sum()), rel=1e-6)


@pytest.fixture(scope="module")
def glass(render_sequence):
    return Sequence(render_sequence("mirror_glass", frames=8, output_size=(64, 64), reference_spp=64))


def test_refracted_caustics_keep_their_light(glass):
    def energy(window):
        frames, _ = run_method("svgf", glass, overrides={"firefly_keep_window": window})
        return evaluate_frames([o for _, o, _ in frames], glass, with_flip=False, regions=False)["mean"]["energy"]

    noisy = evaluate_frames([glass.frame(i).color for i in range(len(glass))], glass, with_flip=False,
                            regions=False)["mean"]["energy"]
    kept, dropped = energy(16.0), energy(0.0)
    assert abs(kept - noisy) < abs(dropped - noisy) - 0.01, (noisy, kept, dropped)
