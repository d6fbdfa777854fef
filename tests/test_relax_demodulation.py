"""ReLAX's two demodulations (denoise/relax/demodulate.py ``demodulation_factors``, docs/DENOISERS.md "ReLAX
demodulation"): NRD's per-lobe factors (the default) and the total directional albedo (``nrd_factors: false``,
SVGF's factor).

Reprojection and the a-trous mix demodulated values across pixels and remodulate them with another pixel's factor,
which keeps energy only where a signal is proportional to its factor. On a glossy_gallery render (rough conductors
before a checkered wall, a dolly camera; 96x96 as val, 8 frames) ReLAX with NRD's factors keeps 0.975 of the
reference's mean brightness with the factors of absent lobes in its supersampled factors (``factor_presence:
false``) where the noisy input keeps 0.983, 0.978 with them left out (the default: a metal has no diffuse lobe),
and 0.983 with the total albedo. Measured with the
firefly clamp off, which clips rare bright samples by design (docs/DENOISERS.md "Firefly clamp"). The default stays
NRD's: the total factor leaves texture in the signals on the project's renders, which the a-trous blurs
(tests/test_history_convention.py's static jittered view keeps 0.88 of the reference's high-frequency energy with
it, the test asks 0.93).
"""

from __future__ import annotations

import pytest
import torch

from rtdenoise.app.methods import run_method
from rtdenoise.denoise.relax.demodulate import demodulation_factors
from rtdenoise.evaluate import evaluate_frames
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")
NO_FIREFLY_CLAMP = {"firefly_ratio": 1e6, "firefly_sigma": 1e6}


@pytest.fixture(scope="module")
def gallery(render_sequence):
    return Sequence(render_sequence("glossy_gallery", frames=8, output_size=(96, 96), reference_spp=64))


def energy(seq, overrides):
    frames, _ = run_method("relax", seq, overrides={**NO_FIREFLY_CLAMP, **overrides})
    return evaluate_frames([o for _, o, _ in frames], seq, with_flip=False, regions=False)["mean"]["energy"]


def test_total_albedo_demodulation_keeps_the_energy_of_a_textured_glossy_scene(gallery):
    noisy = evaluate_frames([gallery.frame(i).color for i in range(len(gallery))], gallery, with_flip=False,
                            regions=False)["mean"]["energy"]
    total, nrd = energy(gallery, {"nrd_factors": False}), energy(gallery, {"factor_presence": False})
    assert abs(total - noisy) <= 0.005, f"total-albedo factors: energy {total:.4f}, noisy input {noisy:.4f}"
    assert nrd < noisy - 0.006, f"NRD's per-lobe factors: energy {nrd:.4f}, noisy input {noisy:.4f}"
    present = energy(gallery, {})
    assert present > nrd + 0.002, f"with factor_presence: energy {present:.4f}, without {nrd:.4f}"


def test_the_default_factors_are_nrd_s_and_the_total_albedo_is_reachable():
    albedo = torch.tensor([0.5, 0.0, 0.8]).view(1, 3, 1, 1)
    f_env = torch.tensor([0.04, 0.9, 0.04]).view(1, 3, 1, 1)
    r = torch.full((1, 1, 1, 1), 0.5)
    fd, fs = demodulation_factors(albedo, f_env, r)
    assert torch.allclose(fd, 0.02 + 0.98 * (1 - f_env) * albedo)
    assert torch.allclose(fs, 0.02 + 0.98 * f_env * (0.1 + 0.9 * r))
    fd, fs = demodulation_factors(albedo, f_env, r, nrd=False)
    assert torch.equal(fd, albedo + f_env) and torch.equal(fs, albedo + f_env)
