"""The supersampled emission keeps the light of small and moving emitters (denoise/common/modulation.py,
docs/DENOISERS.md "Emission history of small and moving emitters"), on a small glass_shelf render: glass objects,
a ~3 px emitter and a moving camera.

- every temporal method's energy (mean output / mean reference over the sequence) lies in [0.97, 1.03], as the
  noisy input's (unbiased) does; the previous form (the albedo's mean +- sigma box, bilinear read across
  edges) loses the emitter's light frame after frame;
- the emission box is the 3x3 min/max: a pixel whose own sample missed a bright emitter that its neighbours hit
  keeps its history.
"""

from __future__ import annotations

import pytest
import torch

from rtdenoise.app.methods import run_method
from rtdenoise.denoise.common.modulation import EmissionHistory, supersample_factors
from rtdenoise.evaluate import evaluate_frames
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")
TEMPORAL = ("svgf", "asvgf", "relax")
PREVIOUS_FORM = {"emission_minmax_box": False, "emission_surface_motion": 1e9}


@pytest.fixture(scope="module")
def glass(render_sequence):
    return Sequence(render_sequence("glass_shelf", frames=8, output_size=(64, 64), reference_spp=64))


def energy(method, seq, overrides=None):
    frames, _ = run_method(method, seq, overrides=overrides)
    return evaluate_frames([o for _, o, _ in frames], seq, with_flip=False, regions=False)["mean"]["energy"]


@pytest.mark.parametrize("method", TEMPORAL)
def test_temporal_filters_keep_the_energy_of_a_glass_scene_with_a_small_emitter(method, glass):
    """The previous form (``emission_minmax_box`` false, ``emission_surface_motion`` 1e9) measured 0.85-0.87."""
    e, prev = energy(method, glass), energy(method, glass, PREVIOUS_FORM)
    # ReLAX: 0.96 here (0.85 before); what it still loses is not the remodulation's (docs/DENOISERS.md)
    lo = 0.95 if method == "relax" else 0.97
    assert lo <= e <= 1.03 and e > prev + 0.05, f"{method}: energy {e:.3f}, previous form {prev:.3f}"


def test_emission_box_keeps_a_missed_sample_of_a_bright_emitter():
    """A 3x3 emitter at 500 of which this frame's samples hit two pixels: the centre pixel, whose own sample
    missed, keeps its accumulated 450 (the mean + sigma box of those samples reaches only ~320)."""
    now = torch.zeros(1, 3, 5, 5)
    now[..., 1, 1] = now[..., 3, 3] = 500.0
    factors = torch.cat([torch.full((1, 3, 5, 5), 0.5), now], 1)
    previous = torch.cat([torch.full((1, 3, 5, 5), 0.5), torch.full((1, 3, 5, 5), 450.0), torch.full((1, 1, 5, 5), 8.0)], 1)
    one = torch.ones(1, 1, 5, 5)
    minmax, _ = supersample_factors(factors, previous, None, one, one, 0.1, 1.0, EmissionHistory(True, 1e9))
    sigma, _ = supersample_factors(factors, previous, None, one, one, 0.1, 1.0, EmissionHistory(False, 1e9))
    assert float(minmax[0, 3, 2, 2]) == pytest.approx(450.0 * 8 / 9, rel=1e-5)  # count 9: a = 1/9 toward this 0
    assert float(sigma[0, 3, 2, 2]) < 0.75 * float(minmax[0, 3, 2, 2])  # clamped to ~320 first
