"""Metrics against hand-computed values on real images (the conformance references), not only against themselves."""

from __future__ import annotations

import math

import flip_evaluator
import numpy as np
import pytest
import torch

from rtdenoise import metrics as M
from rtdenoise.sequence import Sequence


@pytest.fixture(scope="module")
def ref(conformance_dir):
    return Sequence(conformance_dir / "room_x1").reference(1).color


def _inverse_tonemap(y):
    lin = torch.where(y <= 0.04045, y / 12.92, ((y + 0.055) / 1.055) ** 2.4)
    return lin / (1 - lin)


def test_tonemap_matches_hand_values():
    x = torch.tensor([0.0, 1.0, 3.0]).view(1, 3, 1, 1)
    # x/(1+x) = 0, 0.5, 0.75 then sRGB: 1.055 y^(1/2.4) - 0.055
    expected = [0.0, 1.055 * 0.5 ** (1 / 2.4) - 0.055, 1.055 * 0.75 ** (1 / 2.4) - 0.055]
    assert torch.allclose(M.tonemap(x).flatten(), torch.tensor(expected), atol=1e-6)


def test_psnr_of_known_offset_on_real_image(ref):
    d = 0.01
    y = M.tonemap(ref).double()
    shift = (y < 0.98).double()  # offset only where it stays inside the display range
    x = _inverse_tonemap(y + d * shift).float()
    frac = shift.mean().item()
    expected = 10 * math.log10(1 / (d * d * frac))
    assert M.psnr(x, ref).item() == pytest.approx(expected, abs=0.02)


def test_psnr_identical_is_infinite(ref):
    assert math.isinf(M.psnr(ref, ref).item())


def test_ssim_of_constant_images_matches_formula():
    # constant display values a, b: SSIM = (2ab + C1) / (a^2 + b^2 + C1), C1 = (0.01)^2 (contrast terms are 1)
    a, b = 0.5, 0.6
    xa, xb = (_inverse_tonemap(torch.full((1, 3, 16, 16), v, dtype=torch.float64)).float() for v in (a, b))
    c1 = 0.01**2
    assert M.ssim(xa, xb).item() == pytest.approx((2 * a * b + c1) / (a * a + b * b + c1), abs=1e-4)


def test_ssim_identical_is_one_and_noise_lowers_it(ref):
    assert M.ssim(ref, ref).item() == pytest.approx(1.0, abs=1e-6)
    noisy = ref * torch.exp(torch.randn_like(ref, generator=torch.Generator().manual_seed(0)) * 0.5)
    assert M.ssim(noisy, ref).item() < 0.95


def test_relmse_matches_numpy(ref):
    x = ref * 1.1 + 0.02
    r = ref.double().numpy()
    expected = np.mean((x.double().numpy() - r) ** 2 / (r**2 + 0.01))
    assert M.relmse(x, ref).item() == pytest.approx(expected, rel=1e-5)


def test_flip_passes_reference_first(conformance_dir, ref):
    noisy = Sequence(conformance_dir / "room_x1").frame(1).color
    r = np.ascontiguousarray(ref[0].permute(1, 2, 0).numpy())
    t = np.ascontiguousarray(noisy[0].clamp_min(0).permute(1, 2, 0).numpy())
    _, expected, _ = flip_evaluator.evaluate(r, t, "HDR", applyMagma=False)
    assert M.flip(noisy, ref).item() == pytest.approx(expected, rel=1e-6)
    assert M.flip(ref, ref).item() == 0.0


def test_temporal_error_hand_value():
    a = torch.zeros(1, 3, 4, 4)
    b = torch.ones(1, 3, 4, 4)  # tonemap(1) = 0.7354
    step = M.tonemap(b)[0, 0, 0, 0].item()
    assert M.temporal_error(a, a, b, a).item() == pytest.approx(step, abs=1e-6)  # output froze, reference moved
    assert M.temporal_error(b, a, b, a).item() == pytest.approx(0.0, abs=1e-7)  # output follows reference


def test_nonfinite_outputs_score_badly_not_nan(ref):
    x = ref.clone()
    x[..., :4, :4] = float("nan")
    x[..., 10, 10] = float("inf")
    for v in M.frame_metrics(x, ref).values():
        assert math.isfinite(v)
    assert M.psnr(x, ref).item() < 60


def test_energy_is_mean_output_over_mean_reference_per_frame_and_over_the_sequence(conformance_dir):
    from rtdenoise.evaluate import evaluate_frames

    seq = Sequence(conformance_dir / "room_x1")
    refs = [seq.reference(i).color for i in range(len(seq))]
    gains = [1.0, 0.5, 2.0, 1.0]
    outs = [g * r for g, r in zip(gains, refs)]
    outs[3] = outs[3].clone()
    outs[3][..., 0, 0] = float("nan")  # a non-finite pixel counts as black, never as NaN energy
    res = evaluate_frames(outs, seq, with_flip=False)
    per = [f["energy"] for f in res["per_frame"]]
    assert per[:3] == pytest.approx(gains[:3], rel=1e-5)
    assert 0.99 < per[3] < 1.0
    means = [r.mean().item() for r in refs]
    expected = sum(g * m for g, m in zip(gains, means)) / sum(means)  # ratio of the sums, not a mean of ratios
    assert res["mean"]["energy"] == pytest.approx(expected, rel=1e-3)
    assert M.frame_metrics(refs[0], refs[0], with_flip=False)["energy"] == pytest.approx(1.0, abs=1e-6)
