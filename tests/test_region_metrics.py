"""The region scores of ``rtdenoise eval``: ``halo_db`` (error next to emitters) and ``edge_hue`` (colour at geometry
edges), on the conformance room (an outside renderer's frames: one area light, five objects)."""

from __future__ import annotations

import math

import torch

from rtdenoise.evaluate import evaluate_frames
from rtdenoise.metrics import emitter_edge_masks, geometry_edge_mask
from rtdenoise.sequence import Sequence


def _noisy(ref: torch.Tensor, i: int) -> torch.Tensor:
    g = torch.Generator().manual_seed(i)
    return ref * (1 + 0.05 * torch.randn(ref.shape, generator=g)).clamp(min=0)


def test_masks_follow_the_emitter_and_the_edges(conformance_dir):
    f = Sequence(conformance_dir / "room_x1").frame(0)
    band, rest = emitter_edge_masks(f.emission, (64, 64), 3)
    emitter = f.emission.mean(1, keepdim=True) > 0
    assert band.any() and rest.any() and not (band & rest).any()
    assert not (rest & emitter).any()  # every emitter pixel is near an emitter
    edges = geometry_edge_mask(f.depth, (64, 64), f.object_id)
    assert 0.05 < edges.float().mean() < 0.6  # a room of five objects: edges are a minority, not nothing
    # 2x: the masks come at output size from the input-size G-buffers
    f2 = Sequence(conformance_dir / "room_x2").frame(0)
    assert geometry_edge_mask(f2.depth, (64, 64), f2.object_id).shape[-2:] == (64, 64)


def test_a_dark_ring_around_the_light_raises_halo_db(conformance_dir):
    seq = Sequence(conformance_dir / "room_x1")
    refs = [seq.reference(i).color for i in range(len(seq))]
    plain = evaluate_frames((_noisy(r, i) for i, r in enumerate(refs)), seq, with_flip=False)["mean"]
    rings = []
    for i, r in enumerate(refs):
        band, _ = emitter_edge_masks(seq.frame(i, ["emission"]).emission, (64, 64), 3)
        rings.append(_noisy(r, i) * (1 - 0.6 * band.float()))
    ringed = evaluate_frames(iter(rings), seq, with_flip=False)["mean"]
    assert math.isfinite(plain["halo_db"]) and ringed["halo_db"] > plain["halo_db"] + 3, (plain, ringed)


def test_a_cyan_outline_raises_edge_hue(conformance_dir):
    seq = Sequence(conformance_dir / "room_x1")
    cyan = torch.tensor([0.0, 1.0, 1.0]).view(1, 3, 1, 1)
    plain, outlined = [], []
    for i in range(len(seq)):
        r = seq.reference(i).color
        f = seq.frame(i, ["depth", "object_id"])
        e = geometry_edge_mask(f.depth, (64, 64), f.object_id).float()
        plain.append(_noisy(r, i))
        outlined.append(_noisy(r, i) + 0.3 * e * cyan * r.mean(1, keepdim=True))
    a = evaluate_frames(iter(plain), seq, with_flip=False)["mean"]
    b = evaluate_frames(iter(outlined), seq, with_flip=False)["mean"]
    assert 0.5 < a["edge_hue"] < 2.0 and b["edge_hue"] > 2 * a["edge_hue"], (a["edge_hue"], b["edge_hue"])
