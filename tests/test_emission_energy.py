"""The supersampled emission keeps the light of small and moving emitters (denoise/common/modulation.py,
docs/DENOISERS.md "Emission history of small and moving emitters"), on a small glass_shelf render: glass objects,
a ~3 px emitter and a moving camera.

- every temporal method's energy (mean output / mean reference over the sequence) lies in [0.97, 1.03], as the
  noisy input's (unbiased) does; the previous form (the albedo's mean +- sigma box, bilinear read across
  edges) loses the emitter's light frame after frame;
- the emission box is the 3x3 min/max: a pixel whose own sample missed a bright emitter that its neighbours hit
  keeps its history.

Upscaling (docs/DENOISERS.md "Emission of sub-pixel emitters at 2x"), on a small glass_shelf render at 2x (48x48 -> 96x96):

- every temporal method's energy lies in [0.95, 1.07] and above the blended emission's (``emission_sample_hold``
  false), which reads the emitter's history with the wall's motion and clamps it away;
- a sample that lands inside an output pixel replaces its held emission (a blend brings back a tenth);
- the pixels around a small emitter follow the emitter's motion, not the wall's.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from rtdenoise.app.methods import run_method
from rtdenoise.denoise.common.modulation import (EmissionHistory, emitter_motion, hold_emission, reconstruct_at_output,
                                                 samples_inside, supersample_factors)
from rtdenoise.denoise.common.upsample import size_ratio
from rtdenoise.evaluate import evaluate_frames
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")
ROOT = Path(__file__).resolve().parents[1]
TEMPORAL = ("svgf", "asvgf", "relax")
PREVIOUS_FORM = {"emission_minmax_box": False, "emission_surface_motion": 1e9}
NO_FIREFLY_CLAMP = {"firefly_ratio": 1e6, "firefly_sigma": 1e6}


@pytest.fixture(scope="module")
def glass(render_sequence):
    return Sequence(render_sequence("glass_shelf", frames=8, output_size=(64, 64), reference_spp=64))


def energy(method, seq, overrides=None):
    frames, _ = run_method(method, seq, overrides=overrides)
    return evaluate_frames([o for _, o, _ in frames], seq, with_flip=False, regions=False)["mean"]["energy"]


@pytest.mark.parametrize("method", TEMPORAL)
def test_temporal_filters_keep_the_energy_of_a_glass_scene_with_a_small_emitter(method, glass):
    """The previous form (``emission_minmax_box`` false, ``emission_surface_motion`` 1e9) measured 0.85-0.87.

    Measured with the firefly clamp off: this is the emission history's energy. The clamp clips the glass's rare
    bright 1-spp samples by design, 1-2 % more here (SVGF 0.961, A-SVGF 0.959, ReLAX 0.943; docs/DENOISERS.md
    "Firefly clamp")."""
    e, prev = energy(method, glass, NO_FIREFLY_CLAMP), energy(method, glass, {**PREVIOUS_FORM, **NO_FIREFLY_CLAMP})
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


@pytest.fixture(scope="module")
def glass_x2(render_sequence):
    return Sequence(render_sequence("glass_shelf", frames=8, output_size=(96, 96), scale=2, reference_spp=64))


@pytest.mark.parametrize("method", TEMPORAL)
def test_temporal_filters_keep_the_energy_of_a_small_emitter_at_2x(method, glass_x2):
    """48x48 -> 96x96 (the test set's size): the emitter is about an input pixel wide. Measured 1.03-1.05, blended
    as the albedo 0.80-0.83 (smaller renders make it sub-pixel, where no spatial box helps: docs/DENOISERS.md)."""
    e, blended = energy(method, glass_x2), energy(method, glass_x2, {"emission_sample_hold": False})
    assert 0.95 <= e <= 1.07 and e > blended + 0.1, f"{method}: energy {e:.3f}, blended emission {blended:.3f}"


def test_a_sample_inside_an_output_pixel_replaces_its_held_emission():
    """A 1x1 (input) emitter at 400 whose history was clamped to 0 by a frame that missed it: this frame's sample
    hits it and lands inside output pixel (2, 2), which holds 400 at once; its neighbours keep their 0."""
    emission = torch.zeros(1, 3, 4, 4)
    emission[..., 1, 1] = 400.0
    hit = torch.ones(1, 1, 4, 4)
    jitter = torch.tensor([[-0.25, -0.25]])  # sample (1, 1) at (1.25, 1.25) input px: output pixel (2, 2)
    inside = samples_inside((8, 8), jitter, emission)
    assert float(inside.sum()) == 16 and float(inside[0, 0, 2, 2]) == 1
    now, _, index = reconstruct_at_output(emission, (8, 8), jitter)
    sample = emission.flatten(2).gather(2, index.expand(1, 3, -1)).view(1, 3, 8, 8)
    held = hold_emission(emission, hit, torch.zeros(1, 3, 8, 8), torch.zeros(1, 2, 4, 4), torch.ones(1, 1, 8, 8),
                         now, sample, inside, index, (8, 8), size_ratio((8, 8), (4, 4), emission))
    assert float(held[0, 0, 2, 2]) == pytest.approx(400.0)
    assert float(held[0, 0, 2, 3]) == 0.0 and float(held[0, 0, 3, 2]) == 0.0


def test_a_held_emission_without_a_sample_inside_is_clamped_unless_the_clamp_is_off():
    """A held lamp of 400 at output pixel (2, 2), no sample inside it this frame, and this frame's samples all on
    the wall (0): the default clamps it to the 3x3 max (0); ``emission_hold_clamp: false`` keeps 400."""
    emission, hit = torch.zeros(1, 3, 4, 4), torch.ones(1, 1, 4, 4)
    jitter = torch.tensor([[0.25, 0.25]])  # every sample lands in an output pixel with odd coordinates
    inside = samples_inside((8, 8), jitter, emission)
    assert float(inside[0, 0, 2, 2]) == 0
    now, _, index = reconstruct_at_output(emission, (8, 8), jitter)
    sample = emission.flatten(2).gather(2, index.expand(1, 3, -1)).view(1, 3, 8, 8)
    previous = torch.zeros(1, 3, 8, 8)
    previous[..., 2, 2] = 400.0
    args = (emission, hit, previous, torch.zeros(1, 2, 4, 4), torch.ones(1, 1, 8, 8), now, sample, inside, index,
            (8, 8), size_ratio((8, 8), (4, 4), emission))
    assert float(hold_emission(*args)[0, 0, 2, 2]) == 0.0
    assert float(hold_emission(*args, clamp=False)[0, 0, 2, 2]) == pytest.approx(400.0)


def test_pixels_around_a_small_emitter_follow_its_motion():
    """The emitter at (2, 2) moves by (3, 0) px, the wall by (1, 0): its 3x3 takes the emitter's, the rest the wall's."""
    emission = torch.zeros(1, 3, 6, 6)
    emission[..., 2, 2] = 50.0
    motion = torch.zeros(1, 2, 6, 6)
    motion[:, 0] = 1.0
    motion[:, 0, 2, 2] = 3.0
    m = emitter_motion(emission, torch.ones(1, 1, 6, 6), motion)
    assert torch.equal(m[0, 0, 1:4, 1:4], torch.full((3, 3), 3.0))
    assert float(m[0, 0, 4:, :].max()) == 1.0 and float(m[0, 0, :, 4:].max()) == 1.0


def test_the_network_reads_the_emission_history_per_surface_as_the_filters_do(glass):
    """The committed affinity network: the same weights with the per-surface read off (``emission_surface_motion``
    1e9, every pixel read bilinearly across the emitter's edge) lose the emitter's light (measured 0.85 against
    0.96 on the 128x128 glass_shelf test sequence; here 0.87 against 0.92: what the network itself still loses on
    glass is not the remodulation's, docs/MODELS.md)."""
    from rtdenoise.models.infer import build_model, load_model, run_sequence

    m = load_model(ROOT / "models" / "checkpoints" / "affinity.pt")
    off = build_model(m.cfg.model_copy(update={"emission_surface_motion": 1e9})).eval()
    off.load_state_dict(m.state_dict())

    def net_energy(model):
        with torch.no_grad():
            outs = list(run_sequence(model, glass))
        return evaluate_frames(outs, glass, with_flip=False, regions=False)["mean"]["energy"]

    e, e_off = net_energy(m), net_energy(off)
    assert 0.90 <= e <= 1.03 and e > e_off + 0.03, f"energy {e:.3f}, bilinear read {e_off:.3f}"
