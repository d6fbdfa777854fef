"""The fused passes the SVGF and A-SVGF steps run equal their reference forms on real renders: the a-trous level
(:func:`svgf_level` vs the generic level with :func:`svgf_weight`), the 7x7 variance estimate and the firefly
bound, in their outputs and in their gradients with respect to the params tensors (what tuning follows)."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from rtdenoise.denoise.common.color import luminance
from rtdenoise.denoise.common.firefly import neighbour_bound, reference_neighbour_bound
from rtdenoise.denoise.common.modulation import demodulate
from rtdenoise.denoise.svgf.atrous import reference_svgf_level, svgf_level
from rtdenoise.denoise.svgf.filter_moments import reference_spatial_estimate, spatial_estimate, temporal_variance
from rtdenoise.denoise.svgf.params import SVGFParams
from rtdenoise.denoise.svgf.reproject import sample_moments

pytestmark = pytest.mark.usefixtures("one_thread")

KNOBS = ("sigma_l", "sigma_z", "sigma_n")


def inputs(frame, dtype):
    """The demodulated illumination of a real frame, its luminance moments and a variance from them (the 7x7
    estimate of a first frame, as the step computes it), in ``dtype``."""
    frame = frame.to(dtype=dtype)
    p = SVGFParams()
    d = demodulate(frame, p.max_radiance, p.albedo_eps)
    moments = sample_moments(d.illumination)
    h = torch.ones_like(moments[:, :1])
    _, var = reference_spatial_estimate(d.illumination, moments, h, d.guide, p)
    return d, moments, h, var


def params_with_grad(dtype, **settings):
    p = SVGFParams(**settings)
    return dataclasses.replace(p, **{k: getattr(p, k).to(dtype).detach().clone().requires_grad_(True)
                                     for k in KNOBS})


def max_rel(a: torch.Tensor, b: torch.Tensor) -> float:
    return float((a - b).abs().max() / b.abs().max().clamp_min(1e-30))


@pytest.mark.parametrize("symmetric", [True, False])
@pytest.mark.parametrize("level", [0, 1, 2, 3])
def test_fused_atrous_level_equals_the_generic_level(room, level, symmetric):
    d, _, _, var = inputs(room[2], torch.float32)
    p = SVGFParams(symmetric_luminance_weight=symmetric)
    fast = svgf_level(d.illumination, var, d.guide, p, level)
    ref = reference_svgf_level(d.illumination, var, d.guide, p, level)
    assert max_rel(fast[0], ref[0]) < 1e-5
    assert max_rel(fast[1], ref[1]) < 1e-5
    change = (fast[0] - d.illumination).abs().mean() / d.illumination.abs().mean()
    assert float(change) > 5e-3  # the level does filter (1-3 % of the mean per level here)


@pytest.mark.parametrize("level", [0, 2])
def test_fused_atrous_level_has_the_reference_gradients(room, level):
    d, _, _, var = inputs(room[3], torch.float64)
    grads = []
    for fn in (svgf_level, reference_svgf_level):
        p = params_with_grad(torch.float64)
        out, v = fn(d.illumination, var, d.guide, p, level)
        (out.square().mean() + v.mean()).backward()
        grads.append(torch.stack([getattr(p, k).grad for k in KNOBS]))
    assert torch.all(grads[1].abs() > 0)
    assert max_rel(grads[0], grads[1]) < 1e-5


def test_fused_spatial_variance_equals_the_reference(room):
    d, moments, h, _ = inputs(room[1], torch.float64)
    # moments as the temporal pass leaves them after two frames: a noisy second moment, history length 2
    moments = torch.cat([moments[:, :1], moments[:, 1:2] * 1.5], 1)
    h = torch.full_like(h, 2.0)
    grads, outs = [], []
    for fn in (spatial_estimate, reference_spatial_estimate):
        p = params_with_grad(torch.float64)
        illum, var = fn(d.illumination, moments, h, d.guide, p)
        (illum.square().mean() + var.mean()).backward()
        outs.append((illum.detach(), var.detach()))
        grads.append(torch.stack([p.sigma_l.grad, p.sigma_n.grad]))
    assert max_rel(outs[0][0], outs[1][0]) < 1e-5
    assert max_rel(outs[0][1], outs[1][1]) < 1e-5
    assert float(temporal_variance(moments).max()) > 0
    assert torch.all(grads[1].abs() > 0)
    assert max_rel(grads[0], grads[1]) < 1e-5


def test_firefly_bound_is_the_third_brightest_neighbour_exactly(room):
    for frame in room:
        p = SVGFParams()
        d = demodulate(frame, p.max_radiance, p.albedo_eps)
        lum = luminance(d.illumination) * d.guide.hit
        assert all(torch.equal(a, b) for a, b in zip(neighbour_bound(lum), reference_neighbour_bound(lum)))
    # ties and zeros: a constant patch and a black border
    lum = torch.zeros(1, 1, 9, 9)
    lum[..., 2:7, 2:7] = 0.5
    assert all(torch.equal(a, b) for a, b in zip(neighbour_bound(lum), reference_neighbour_bound(lum)))
