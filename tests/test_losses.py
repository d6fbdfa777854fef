"""Training losses (training/losses.py, flip_loss.py, vgg_loss.py, perceptual.py) on the conformance renders."""

from __future__ import annotations

import math

import flip_evaluator
import kornia
import numpy as np
import pytest
import torch
from pydantic import ValidationError

from rtdenoise.metrics import tonemap
from rtdenoise.sequence import Sequence
from rtdenoise.training.flip_loss import flip_error_map, flip_loss
from rtdenoise.training.losses import (
    DenoiseLoss,
    LossConfig,
    l1_loss,
    temporal_dssim_loss,
    temporal_mc_loss,
)
from rtdenoise.training.perceptual import RandomFeatures, random_features_loss
from rtdenoise.training.vgg_loss import VGG16Features, VGGWeightsError, vgg_loss


@pytest.fixture(scope="module")
def room(conformance_dir):
    """Frames 0..3 of room_x1 (64x64, camera panning, moving sphere): noisy 1 spp and 256 spp references."""
    s = Sequence(conformance_dir / "room_x1")
    return {
        "noisy": [s.frame(i).color for i in range(4)],
        "ref": [s.reference(i).color for i in range(4)],
    }


def reference_flip(test: torch.Tensor, ref: torch.Tensor) -> tuple[np.ndarray, float]:
    """NVIDIA's flip_evaluator on (1, 3, H, W) display images: (error map (H, W), mean)."""
    # copies: the evaluator decodes sRGB in place in the arrays it is given
    r = np.array(ref[0].permute(1, 2, 0).numpy(), dtype=np.float32, order="C")
    t = np.array(test[0].permute(1, 2, 0).numpy(), dtype=np.float32, order="C")
    error_map, mean, _ = flip_evaluator.evaluate(r, t, "LDR", applyMagma=False)
    return np.asarray(error_map).reshape(r.shape[:2]), float(mean)


def pair(room, kind: str, i: int) -> tuple[torch.Tensor, torch.Tensor]:
    """(test, reference) display images of frame i: noisy, blurred or previous reference against the reference."""
    ref = tonemap(room["ref"][i])
    if kind == "noisy":
        return tonemap(room["noisy"][i]), ref
    if kind == "blurred":
        return kornia.filters.gaussian_blur2d(ref, (7, 7), (1.5, 1.5)), ref
    if kind == "previous_frame":
        return tonemap(room["ref"][i - 1]), ref
    raise ValueError(kind)


# ---------------------------------------------------------------------------------------------------- FLIP


@pytest.mark.parametrize("kind,i", [("noisy", 0), ("noisy", 3), ("blurred", 1), ("previous_frame", 2)])
def test_flip_mean_matches_flip_evaluator_within_one_percent(room, kind, i):
    test, ref = pair(room, kind, i)
    ref_map, ref_mean = reference_flip(test, ref)
    ours = flip_error_map(test, ref)
    assert ref_mean > 0.05  # a real difference, not a near-zero ratio
    assert abs(ours.mean().item() - ref_mean) / ref_mean < 0.01
    # the maps agree pixel by pixel too, not only on average
    assert np.abs(ours[0, 0].numpy() - ref_map).max() < 1e-3


def test_flip_of_an_image_against_itself_is_zero_as_in_flip_evaluator(room):
    ref = tonemap(room["ref"][0])
    assert reference_flip(ref, ref)[1] == 0.0
    assert flip_error_map(ref, ref).abs().max().item() == 0.0


def test_flip_grows_with_blur(room):
    ref = tonemap(room["ref"][0])
    values = [flip_loss(kornia.filters.gaussian_blur2d(ref, (9, 9), (s, s)), ref).item() for s in (0.5, 1.0, 2.0)]
    assert values[0] < values[1] < values[2]


@pytest.mark.parametrize("case", ["identical", "noisy", "flat", "black_vs_white"])
def test_flip_gradients_are_finite(room, case):
    ref = tonemap(room["ref"][0])
    test = {
        "identical": ref.clone(),
        "noisy": tonemap(room["noisy"][0]),
        "flat": torch.full_like(ref, 0.5),
        "black_vs_white": torch.zeros_like(ref),
    }[case]
    target = {"flat": torch.full_like(ref, 0.5), "black_vs_white": torch.ones_like(ref)}.get(case, ref)
    test.requires_grad_(True)
    target = target.clone().requires_grad_(True)
    flip_loss(test, target).backward()
    assert torch.isfinite(test.grad).all() and torch.isfinite(target.grad).all()
    if case in ("identical", "flat"):
        assert test.grad.abs().max().item() == 0.0


def test_flip_gradient_steps_lower_flip_of_a_noisy_frame(room):
    test, ref = pair(room, "noisy", 0)
    x = test.clone().requires_grad_(True)
    start = flip_loss(x, ref).item()
    opt = torch.optim.Adam([x], lr=0.01)
    for _ in range(5):
        opt.zero_grad()
        flip_loss(x, ref).backward()
        opt.step()
    assert flip_loss(x, ref).item() < 0.9 * start


# ---------------------------------------------------------------------------------------------------- L1


@pytest.mark.parametrize("space", ["tonemap", "log"])
def test_l1_is_zero_for_identical_frames_and_positive_for_noisy(room, space):
    ref, noisy = room["ref"][0], room["noisy"][0]
    assert l1_loss(ref, ref, space).item() == 0.0
    assert l1_loss(noisy, ref, space).item() > 0.01


def test_energy_term_sees_lost_light_that_l1_on_display_values_prefers(room):
    # the L1 minimiser of heavy-tailed noise is its median: darker than the mean the reference converges to
    from rtdenoise.training.losses import energy_loss

    ref, noisy = room["ref"][0], room["noisy"][0]
    assert energy_loss(ref, ref).item() == 0.0
    dark = ref * 0.85
    assert energy_loss(dark, ref).item() > 0.01
    # a uniformly 15 % dark frame beats the noisy input in L1 (display values), the energy term says otherwise
    assert l1_loss(dark, ref).item() < l1_loss(noisy, ref).item()
    assert energy_loss(dark, ref).item() > energy_loss(noisy, ref, block=16).item()
    x = dark.clone().requires_grad_(True)
    energy_loss(x, ref).backward()
    assert torch.isfinite(x.grad).all() and (x.grad[ref > 0.01] < 0).float().mean() > 0.99  # pushes it brighter


# ---------------------------------------------------------------------------------------------------- temporal


def test_dssim_form_is_zero_for_a_stable_output_and_penalises_flicker(room):
    ref0 = room["ref"][0]
    assert temporal_dssim_loss(ref0, ref0).item() == 0.0
    # static camera, output that flickers from the clean frame to a 1 spp frame
    assert temporal_dssim_loss(room["noisy"][0], ref0).item() > 0.1


@pytest.mark.parametrize("distance", ["l1", "dssim"])
def test_motion_compensated_form_is_zero_when_out_and_ref_change_identically(room, distance):
    noisy0, ref0 = room["noisy"][0], room["ref"][0]
    # static sequence, output wrong (1 spp noise) but stable: the output changes as the reference does (not at all)
    assert temporal_mc_loss(noisy0, ref0, noisy0, ref0, distance=distance).item() == 0.0
    # moving camera, perfect output: it changes exactly as the reference does
    ref1 = room["ref"][1]
    assert temporal_mc_loss(ref1, ref1, ref0, ref0, distance=distance).item() == 0.0


@pytest.mark.parametrize("distance", ["l1", "dssim"])
def test_motion_compensated_form_penalises_flicker(room, distance):
    ref0 = room["ref"][0]
    # static reference, output alternating between two 1 spp frames
    assert temporal_mc_loss(room["noisy"][1], ref0, room["noisy"][0], ref0, distance=distance).item() > 0.02


def test_dssim_form_penalises_true_motion_but_motion_compensated_form_does_not(room):
    ref0, ref1 = room["ref"][0], room["ref"][1]
    assert temporal_dssim_loss(ref1, ref0).item() > 0.1  # a perfect output pays for the camera's pan
    assert temporal_mc_loss(ref1, ref1, ref0, ref0).item() == 0.0


def test_validity_mask_removes_disoccluded_pixels_from_the_temporal_term(room):
    ref0 = room["ref"][0]
    flicker = ref0.clone()
    flicker[..., :, :32] = room["noisy"][0][..., :, :32]  # flicker only in the left half
    valid = torch.ones(1, 1, 64, 64)
    valid[..., :, :32] = 0
    assert temporal_mc_loss(flicker, ref0, ref0, ref0).item() > 0.01
    assert temporal_mc_loss(flicker, ref0, ref0, ref0, valid=valid).item() == 0.0


# ---------------------------------------------------------------------------------------------------- deep features


def test_random_features_loss_is_zero_for_identical_positive_otherwise_and_fixed_by_seed(room):
    test, ref = pair(room, "noisy", 0)
    a, b = RandomFeatures(seed=0), RandomFeatures(seed=0)
    assert random_features_loss(ref, ref, a).item() == 0.0
    value = random_features_loss(test, ref, a).item()
    assert value > 0.01
    assert random_features_loss(test, ref, b).item() == value
    assert random_features_loss(test, ref, RandomFeatures(seed=1)).item() != value
    assert not list(a.parameters())  # frozen: nothing for an optimiser


@pytest.mark.parametrize("naming", ["features.N", "N"])
def test_vgg_weights_saved_and_loaded_give_identical_outputs(room, tmp_path, naming):
    torch.manual_seed(0)
    saved = VGG16Features()
    state = saved.state_dict()  # torchvision naming: features.N.weight / features.N.bias
    assert "features.0.weight" in state and "features.21.bias" in state
    if naming == "N":
        state = {k.removeprefix("features."): v for k, v in state.items()}
    torch.save(state, tmp_path / "vgg16.pth")
    loaded = VGG16Features().load(tmp_path / "vgg16.pth")
    test, ref = pair(room, "noisy", 0)
    test, ref = test[..., :32, :32], ref[..., :32, :32]
    for f_saved, f_loaded in zip(saved(test), loaded(test)):
        assert torch.equal(f_saved, f_loaded)
    assert vgg_loss(ref, ref, loaded).item() == 0.0
    assert vgg_loss(test, ref, loaded).item() == vgg_loss(test, ref, saved).item() > 0


def test_vgg_weights_file_that_does_not_exist_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere.pth"):
        VGG16Features(["relu1_2"]).load(tmp_path / "nowhere.pth")


def test_vgg_weights_file_that_is_not_a_state_dict_is_named(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("not weights")
    with pytest.raises(VGGWeightsError, match="notes.txt"):
        VGG16Features(["relu1_2"]).load(path)


def test_vgg_weights_with_missing_or_mismatched_keys_name_them(tmp_path):
    torch.manual_seed(0)
    small = VGG16Features(["relu1_2"]).state_dict()  # only features.0 and features.2
    torch.save(small, tmp_path / "short.pth")
    with pytest.raises(VGGWeightsError, match=r"short\.pth.*missing keys.*features\.5\.weight"):
        VGG16Features(["relu2_2"]).load(tmp_path / "short.pth")
    small["features.2.weight"] = torch.zeros(32, 64, 3, 3)
    torch.save(small, tmp_path / "wrong.pth")
    expected = r"wrong\.pth.*features\.2\.weight: file \(32, 64, 3, 3\), VGG-16 \(64, 64, 3, 3\)"
    with pytest.raises(VGGWeightsError, match=expected):
        VGG16Features(["relu1_2"]).load(tmp_path / "wrong.pth")


def test_vgg_loss_config_without_weights_file_is_an_error():
    with pytest.raises(ValidationError, match="vgg_weights"):
        LossConfig(perceptual_kind="vgg")


def test_denoise_loss_with_a_missing_vgg_file_fails_when_built_not_at_the_first_step(tmp_path):
    with pytest.raises(FileNotFoundError, match="absent.pth"):
        DenoiseLoss(LossConfig(perceptual_kind="vgg", vgg_weights=tmp_path / "absent.pth"))


# ---------------------------------------------------------------------------------------------------- DenoiseLoss


def test_loss_config_rejects_an_unknown_key_by_name():
    with pytest.raises(ValidationError, match="l1_wieght"):
        LossConfig(l1_wieght=1.0)


def test_loss_config_defaults_are_flip_and_the_motion_compensated_form():
    c = LossConfig()
    assert (c.perceptual_kind, c.temporal_form, c.l1_space) == ("flip", "motion_compensated", "tonemap")
    assert math.isclose(c.flip_ppd, 67.0206, rel_tol=1e-5)


@pytest.mark.parametrize("kind,form", [("flip", "motion_compensated"), ("random_features", "dssim")])
def test_denoise_loss_is_zero_for_identical_frames_and_the_weighted_sum_of_its_terms_otherwise(room, kind, form):
    config = LossConfig(perceptual_kind=kind, temporal_form=form,
                        l1_weight=1.0, temporal_weight=0.5, perceptual_weight=0.3, energy_weight=0.2)
    loss = DenoiseLoss(config)
    ref0, ref1 = room["ref"][0], room["ref"][1]
    total, terms = loss(ref1, ref1, ref1, ref1)
    assert total.item() == 0.0 and all(v.item() == 0.0 for v in terms.values())

    out = room["noisy"][1].clone().requires_grad_(True)
    total, terms = loss(out, ref1, room["noisy"][0], ref0)
    assert all(v.item() > 0 for v in terms.values())
    expected = 1.0 * terms["l1"] + 0.5 * terms["temporal"] + 0.3 * terms["perceptual"] + 0.2 * terms["energy"]
    assert math.isclose(total.item(), expected.item(), rel_tol=1e-6)
    total.backward()
    assert torch.isfinite(out.grad).all() and out.grad.abs().sum() > 0


def test_denoise_loss_skips_the_temporal_term_on_a_first_frame_and_switched_off_terms(room):
    loss = DenoiseLoss(LossConfig(perceptual_weight=0.0))
    assert loss.perceptual is None
    total, terms = loss(room["noisy"][0], room["ref"][0])
    assert terms["temporal"].item() == 0.0 and terms["perceptual"].item() == 0.0
    assert total.item() == terms["l1"].item() > 0
