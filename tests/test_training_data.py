"""Training clips: crops keep motion consistent, flips/rotations transform motion, jitter and normals correctly,
sampling is a pure function of the sample number (exact resume, disjoint ranks)."""

from __future__ import annotations

import itertools

import pytest
import torch

from rtdenoise.camera import focal_scale
from rtdenoise.models.warp import motion_at_output, output_grid, sample, warp_previous_output
from rtdenoise.sequence import Sequence
from rtdenoise.training.data import ClipDataset, StepSampler, _apply_image_aug, crop_step

CH = ["color", "albedo", "normal", "depth", "motion", "emission", "object_id"]


def _alignment_error(inputs, jitter, t):
    """Median |normal_t - warp(normal_{t-1})| over static hit pixels, both resampled to the unjittered grid."""
    n_prev, n_cur = inputs["normal"][t - 1 : t], inputs["normal"][t : t + 1]
    size = (n_cur.shape[-1], n_cur.shape[-2])
    grid = output_grid(size, n_cur)
    a = sample(n_prev, grid - jitter[t - 1].view(1, 2, 1, 1))
    b = sample(n_cur, grid - jitter[t].view(1, 2, 1, 1))
    m = motion_at_output(inputs["motion"][t : t + 1], jitter[t : t + 1], 1.0, size)
    warped, onscreen = warp_previous_output(a, m, 1.0)
    oid = sample(inputs["object_id"][t : t + 1], grid - jitter[t].view(1, 2, 1, 1), mode="nearest")
    ok = (onscreen > 0) & (oid > 0) & (oid != 4)  # id 4: the moving sphere
    return (warped - b).norm(dim=1, keepdim=True)[ok].median().item()


@pytest.fixture(scope="module")
def room(conformance_dir):
    return conformance_dir / "room_x1"


def test_every_flip_and_rotation_keeps_motion_aligned(room):
    ds = ClipDataset([room], CH, clip_frames=2, crop=None, augment=False)
    base = ds[0]
    err0 = _alignment_error(base["inputs"], base["jitter"], 1)
    seen = set()
    for n in range(64):
        ds.augment = True
        s = ds[n]
        key = (s["inputs"]["color"][0, 0, 0, 0].item(), s["inputs"]["color"][0, 0, -1, -1].item())
        seen.add(key)
        err = _alignment_error(s["inputs"], s["jitter"], 1)
        assert err < max(0.05, 2 * err0), f"sample {n}: alignment {err:.3f} vs {err0:.3f} unaugmented"
    assert len(seen) >= 6  # several of the 8 flip/rotation combinations were exercised


def _n_dot_view(normal, fov_x):
    """n . (direction to the camera) per pixel from the camera model alone (square image, camera at the origin)."""
    h, w = normal.shape[-2:]
    g = output_grid((w, h), normal)
    k = focal_scale(fov_x).item()
    x = -(g[:, 0:1] / w - 0.5) / k  # camera-space ray (left, up, forward), forward = 1
    y = -(g[:, 1:2] / h - 0.5) / k
    ray = torch.cat([x, y, torch.ones_like(x)], 1)
    return ray / ray.norm(dim=1, keepdim=True)


@pytest.mark.parametrize("flip, rot", list(itertools.product([False, True], range(4))))
def test_normal_transform_matches_a_turned_camera(room, flip, rot):
    """After the image is flipped/rotated, normals expressed in the camera's frame must face the same rays:
    n_cam . ray at each pixel equals the original at the pixel it came from."""
    from rtdenoise.training.data import _aug_matrix, _camera_axes, transform_normals

    seq = Sequence(room)
    f = seq.frame(1, channels=["normal"])
    axes = _camera_axes(seq.meta.per_frame[1].camera.to_world)
    fov = seq.meta.per_frame[1].camera.fov_x
    cam_n = torch.einsum("ij,kjhw->kihw", axes, f.normal)
    before = (cam_n * _n_dot_view(f.normal, fov)).sum(1, keepdim=True)
    n_aug = transform_normals(_apply_image_aug(f.normal, flip, rot), _aug_matrix(flip, rot), axes)
    cam_aug = torch.einsum("ij,kjhw->kihw", axes, n_aug)
    after = (cam_aug * _n_dot_view(n_aug, fov)).sum(1, keepdim=True)
    assert torch.allclose(after, _apply_image_aug(before, flip, rot), atol=1e-5)


def test_crops_of_upscaled_sequences_stay_aligned(conformance_dir):
    ds = ClipDataset([conformance_dir / "room_x2"], ["color"], clip_frames=1, crop=32, augment=False, seed=3)
    seq = Sequence(conformance_dir / "room_x2")
    full_ref = [seq.reference(i).color[0] for i in range(len(seq))]
    for n in range(10):
        s = ds[n]
        c, r = s["inputs"]["color"][0], s["reference"][0]
        assert c.shape[-1] * 2 == r.shape[-1] == 32
        # find the crop in the full reference: the crop must come from an even output offset of a frame
        found = any((fr.unfold(1, 32, 1).unfold(2, 32, 1) == r[:, None, None]).all(0).all(-1).all(-1).nonzero().remainder(2).eq(0).all()
                    for fr in full_ref)
        assert found


def test_crop_step_of_fractional_scales():
    assert [crop_step(s) for s in (1.0, 1.3, 1.5, 1.7, 2.0, 3.0)] == [1, 10, 2, 10, 1, 1]


def test_sampling_is_a_function_of_the_sample_number(room):
    a = ClipDataset([room], CH, 2, crop=32, seed=7)
    b = ClipDataset([room], CH, 2, crop=32, seed=7)
    for n in (0, 5, 123456):
        assert torch.equal(a[n]["inputs"]["color"], b[n]["inputs"]["color"])
    assert not torch.equal(a[0]["inputs"]["color"], a[1]["inputs"]["color"])


def test_step_sampler_resumes_and_splits_ranks():
    full = list(StepSampler(0, 6, 2))
    assert list(StepSampler(3, 6, 2)) == full[6:]
    r0, r1 = list(StepSampler(0, 3, 2, 0, 2)), list(StepSampler(0, 3, 2, 1, 2))
    assert not set(r0) & set(r1) and len(r0) == len(r1) == 6


def test_crops_fit_when_the_output_is_not_input_times_scale(render_sequence):
    # scale 3 at 32x32 output: input round(32 / 3) = 11 px spans 33 "output" px of a 32-px frame
    seq_dir = render_sequence("smoke", frames=2, output_size=(32, 32), scale=3, reference_spp=4)
    seq = Sequence(seq_dir)
    assert seq.meta.input_size[0] * 3 > seq.meta.output_size[0]
    ds = ClipDataset([seq_dir], ["color"], clip_frames=1, crop=30, augment=False, seed=0)
    shapes = {tuple(ds[n]["reference"].shape[-2:]) for n in range(40)}
    assert shapes == {(30, 30)}, shapes
