"""Numeric hazards of the filters and the projection, each at the input that exposed it.

- A-SVGF's antilag lambda does not depend on the exposure (its denominator's floor is relative to the frame);
- a 16-bit state keeps the luminance moments of a bright scene (L^2 overflowed fp16 above L = 256);
- ``project`` sends a point behind the camera off screen instead of mirroring it onto the image;
- the analytic motion of a background direction behind the previous camera is off screen, never 0.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import torch

from rtdenoise.camera import look_at, project
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).parent / "data" / "conformance" / "room_x1"
RADIANCE = ("color", "diffuse", "specular", "reshade", "emission")

pytestmark = pytest.mark.usefixtures("one_thread")


def scaled(f, s):
    return dataclasses.replace(f, **{n: getattr(f, n) * s for n in RADIANCE})


def test_asvgf_lambda_is_the_same_at_a_ten_thousand_times_darker_exposure(room):
    """The room's moving objects trigger lambda 0.16 on average; with every radiance x 1e-4 an absolute 1e-3 floor
    in lambda's denominator held it at 0.02 (the darker scene never reacted to its changes)."""
    d = Denoiser("asvgf")
    with torch.no_grad():
        _, bright = d(room)
        _, dark = d([scaled(f, 1e-4) for f in room])
    assert float(bright.antilag.mean()) > 0.1
    assert float((bright.antilag - dark.antilag).abs().max()) < 1e-3


@pytest.mark.parametrize("method", ["svgf", "asvgf", "relax"])
def test_half_precision_state_keeps_the_moments_of_a_bright_scene(method, room):
    """The room x 3000 (luminance in the thousands): float16 frames and state against float32. With L^2 stored in
    fp16 it clamped to 65504, the variance came out 0 and those pixels were left unfiltered: 17-24 % mean relative
    error against float32, against 0.3-1.7 % at the room's own exposure."""
    frames = [scaled(f, 3000.0) for f in room]
    d = Denoiser(method)
    with torch.no_grad():
        ref, _ = d(frames)
        half, state = d([f.to(dtype=torch.float16) for f in frames])
    hit = room[-1].depth > 0
    rel = ((half[-1].float() - ref[-1]).abs() / (ref[-1].abs() + 0.3)).mean(1, keepdim=True)[hit]
    assert float(rel.mean()) < 0.03, float(rel.mean())


def test_project_sends_points_behind_the_camera_off_screen():
    """A point 2 units behind a camera looking down +z projects (mirrored) onto the image centre without a guard."""
    cam = torch.tensor(look_at([0, 0, 0], [0, 0, 1], [0, 1, 0]), dtype=torch.float64)[None]
    pts = torch.tensor([0.1, 0.05, -2.0], dtype=torch.float64).view(1, 3, 1, 1)
    px, z = project(pts, cam, torch.tensor([60.0], dtype=torch.float64), (64, 48))
    assert float(z) < 0
    x, y = float(px[0, 0]), float(px[0, 1])
    assert not (-64 <= x <= 2 * 64 and -48 <= y <= 2 * 48), (x, y)


def test_background_behind_the_previous_camera_gets_off_screen_motion():
    """A camera that turned 180 degrees: every background direction of this frame is behind the previous camera,
    so its motion is (-2 W, -2 H) (off screen from every pixel), not 0 (the same pixel's history)."""
    from rtdenoise.data_gen.gbuffer import CameraState
    from rtdenoise.data_gen.motion import motion_vectors, off_screen_motion

    size = (8, 6)
    n = size[0] * size[1]
    prev = CameraState(np.array(look_at([0, 0, 0], [0, 0, 1], [0, 1, 0])), 60.0)
    # this frame looks down -z: its background rays all point backwards for the previous camera
    direction = np.tile(np.array([[0.05], [0.02], [-1.0]]), (1, n))
    direction /= np.linalg.norm(direction, axis=0, keepdims=True)
    g = SimpleNamespace(direction=direction, position=np.zeros((3, n)), object_id=np.zeros(n, np.int64),
                        valid=np.zeros(n, bool))
    motion = motion_vectors(g, prev, size, (0.0, 0.0), lambda oid: np.eye(4))
    assert (motion == np.array(off_screen_motion(size), np.float32)[:, None]).all()
