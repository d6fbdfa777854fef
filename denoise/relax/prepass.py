"""ReLAX pass 1 (NRD RELAX_PrePass): 8 rotated Poisson taps, radius scaled by hit distance / frustum size."""

from __future__ import annotations

import math

import torch
from torch import Tensor

from ..common.gbuffer import Guide
from ..common.reproject import _gather
from .weights import geometry_weight, lobe_cos, normal_weight, roughness_weight

# 8 taps of a Vogel (golden-angle) spiral in the unit disk: an even, Poisson-like 8-point set (NRD's own table
# is not copied here); (radius, angle).
_TAPS = [(math.sqrt((k + 0.5) / 8), k * 2.399963229728653) for k in range(8)]


def frustum_size(depth: Tensor, fov_x: Tensor | None, size: tuple[int, int]) -> Tensor:
    """World size of min(W, H) pixels at view depth z (NRD PixelRadiusToWorld with the shorter side)."""
    w, h = size
    # tan in float64: float32 tan differs by an ulp between torch and onnxruntime, and the radius it scales
    # picks taps by rounding (tests/test_export_filters.py)
    tan = math.tan(math.radians(50.0) / 2) if fov_x is None else torch.tan(torch.deg2rad(fov_x.double()) / 2
                                                                            ).to(depth.dtype).view(-1, 1, 1, 1)
    short = (w + h - abs(w - h)) / 2  # min(w, h) without a comparison: a traced (ONNX) size stays dynamic
    return depth * 2 * tan * (short / w)


def _rotation(h: int, w: int, frame_index: int | Tensor, like: Tensor) -> Tensor:
    """Per-pixel kernel rotation (a hash of the pixel and frame), so the 8 taps cover the disk over frames.

    float64 throughout (returned as float64): frac(sin(x) 43758) turns the last ulp of sin into 43758 ulps of the
    angle, and float32 sin differs by an ulp between torch's CPU kernel (Sleef) and onnxruntime in ~19 % of pixels
    (other backends have their own sinf), which moved prepass taps (measured 7e-3 tonemapped); float64 sin
    differences (1e-16) stay far below what moves a tap.
    ``frame_index``: the frame number (an int, or a float64 tensor of shape (1,) in the ONNX graph)."""
    ys, xs = torch.meshgrid(torch.arange(h, dtype=torch.float64, device=like.device),
                            torch.arange(w, dtype=torch.float64, device=like.device), indexing="ij")
    v = torch.frac(torch.sin(xs * 12.9898 + ys * 78.233 + frame_index * 0.61803) * 43758.5453)
    return (v * 2 * math.pi)[None, None]


def prepass(signal: Tensor, hitdist: Tensor | None, guide: Guide, roughness: Tensor | None, radius: float,
            params, fov_x: Tensor | None, frame_index: int | Tensor) -> Tensor:
    """Blur ``signal`` (B, 3, H, W) over 8 taps within radius * saturate(hitdist / frustum) px.

    Weights: plane distance, lobe normal weight (diffuse: roughness 1), roughness weight (specular). The centre
    keeps weight 1 so the blur never drops the pixel's own energy.
    """
    if radius <= 0:
        return signal
    b, _, h, w = signal.shape
    g = guide
    r = roughness if roughness is not None else torch.ones_like(g.depth)
    if hitdist is None:
        factor = torch.ones_like(g.depth)
    else:
        factor = (hitdist / frustum_size(g.depth, fov_x, (w, h)).clamp_min(1e-6)).clamp(0, 1)
        factor = params.min_hit_distance_weight + (1 - params.min_hit_distance_weight) * factor
    rad = radius * factor * g.hit
    rot = _rotation(h, w, frame_index, signal)
    ys, xs = torch.meshgrid(torch.arange(h, device=signal.device), torch.arange(w, device=signal.device),
                            indexing="ij")
    cos_l = lobe_cos(r, params.lobe_angle_fraction, params.lobe_angle_slack_deg)
    packed = torch.cat([signal, g.position, g.normal, g.hit, r], 1)
    num, den = signal, torch.ones_like(g.depth)
    rad64 = rad.double()  # tap offsets are rounded: computed in float64 (see _rotation)
    for tr, ta in _TAPS:
        ang = rot + ta
        ox = torch.round(rad64 * tr * torch.cos(ang)).long()
        oy = torch.round(rad64 * tr * torch.sin(ang)).long()
        qx, qy = xs + ox, ys + oy
        on = ((qx >= 0) & (qx < w) & (qy >= 0) & (qy < h)).to(signal.dtype)
        idx = qy.clamp(0, h - 1) * w + qx.clamp(0, w - 1)
        v = _gather(packed, idx)
        s, xq, nq, hq, rq = v[:, :3], v[:, 3:6], v[:, 6:9], v[:, 9:10], v[:, 10:11]
        wq = (on * hq * g.hit * geometry_weight(g.position, g.normal, g.depth, xq, params.depth_threshold)
              * normal_weight(g.normal, nq, cos_l))
        if roughness is not None:
            wq = wq * roughness_weight(r, rq, params.roughness_fraction)
        num = num + wq * s
        den = den + wq
    return num / den
