"""ReLAX pass 3 (NRD RELAX_HistoryFix): young pixels (h <= 3) take a sparse 5x5 average, stride round(14/(1+h)),
of their colour and luminance moments (NRD's IlluminationAnd2ndMoment: the a-trous's spatial variance of a young
pixel then still sees the spread of the samples it averaged, so a firefly blurred into a blob is filtered as noise)."""

from __future__ import annotations

import torch
from torch import Tensor

from ..common.gbuffer import Guide
from ..common.reproject import _gather
from ..common.taps import Padded
from .pack import COLOURS_AND_MOMENTS, history
from .params import pixel_radius
from .weights import geometry_weight, lobe_cos, normal_weight


def history_fix(packed: Tensor, guide: Guide, roughness: Tensor | None, params, branch_free: bool = False) -> Tensor:
    """Replace slow and fast colour and the moments of pixels with h <= history_fix_frames by a geometry-weighted
    sparse blur.

    One dense pass per distinct stride (h = 1..N gives N strides), each selected where it applies: the work is
    done only for the strides that occur (a converged frame skips the pass entirely). ``branch_free`` computes
    the same blur with each pixel's own stride in one gathered pass (:func:`_per_pixel_stride`): no host-side
    tests and no Python stride values, which depend on the image height (the ONNX export, any size per file).
    """
    n = int(params.history_fix_frames)
    h = history(packed)
    if n <= 0:
        return packed
    base = pixel_radius(params.history_fix_stride, params, packed.shape[-2])
    hs = h.round().clamp(1, n)
    stride_of_pixel = torch.round(base / (1 + hs))
    # a stride that rounds to 0 px (NRD's 14 px at 1080p, scaled to a small frame, for h >= 2 at 96 px) is no fix
    young = (h <= n + 0.5) & (stride_of_pixel >= 1)
    if not branch_free and not bool(young.any()):
        return packed
    g = guide
    r = roughness if roughness is not None else torch.ones_like(g.depth)
    cos_l = lobe_cos(r, params.lobe_angle_fraction, params.lobe_angle_slack_deg)
    col = packed[:, COLOURS_AND_MOMENTS]  # NRD blurs the 2nd moment with the colours
    out = col
    if branch_free:
        out = _per_pixel_stride(col, g, cos_l, stride_of_pixel, params.depth_threshold)
        return torch.cat([torch.where(young, out, col), history(packed)], 1)
    strides = sorted({int(round(base / (1 + k))) for k in range(1, n + 1)} - {0})
    for st in strides:
        sel = young & (stride_of_pixel == st)
        if not bool(sel.any()):
            continue
        out = torch.where(sel, strided_5x5_mean(col, g, cos_l, st, params.depth_threshold), out)
    return torch.cat([out, history(packed)], 1)


def strided_5x5_mean(col: Tensor, g: Guide, cos_l: Tensor, stride: int, threshold: Tensor) -> Tensor:
    """The centre (weight 1) and its 24 neighbours at (i, j) * stride, i, j in -2..2, weighted by hit, plane
    distance and the lobe normal weight ``cos_l``: the history fix's blur, and (stride 1, diffuse lobe) the
    young-pixel mean of :func:`rtdenoise.denoise.relax.atrous.young_spatial_mean`."""
    st = int(stride)
    pc, px, pn, ph = Padded(col, 2 * st), Padded(g.position, 2 * st), Padded(g.normal, 2 * st), Padded(g.hit, 2 * st)
    num, den = col, torch.ones_like(g.hit)
    for j in range(-2, 3):
        for i in range(-2, 3):
            if i == 0 and j == 0:
                continue
            dx, dy = i * st, j * st
            w = (ph.tap(dx, dy) * g.hit
                 * geometry_weight(g.position, g.normal, g.depth, px.tap(dx, dy), threshold)
                 * normal_weight(g.normal, pn.tap(dx, dy), cos_l))
            num = num + w * pc.tap(dx, dy)
            den = den + w
    return num / den


def _per_pixel_stride(col: Tensor, g: Guide, cos_l: Tensor, stride: Tensor, threshold: Tensor) -> Tensor:
    """The 5x5 sparse blur of :func:`history_fix` with stride ``stride`` (B, 1, H, W) per pixel: its 24 taps
    gathered by flat index, out-of-image taps weighted 0 (as the zero padding of the per-stride passes does), the
    same weights summed in the same order."""
    b, _, h, w = col.shape
    ys, xs = torch.meshgrid(torch.arange(h, device=col.device), torch.arange(w, device=col.device), indexing="ij")
    st = stride.long()
    c = col.shape[1]
    packed = torch.cat([col, g.position, g.normal, g.hit], 1)
    num, den = col, torch.ones_like(g.hit)
    for j in range(-2, 3):
        for i in range(-2, 3):
            if i == 0 and j == 0:
                continue
            qx, qy = xs + i * st, ys + j * st
            on = ((qx >= 0) & (qx < w) & (qy >= 0) & (qy < h)).to(col.dtype)
            col_q, position_q, normal_q, hit_q = _gather(packed, qy.clamp(0, h - 1) * w + qx.clamp(0, w - 1)
                                                         ).split([c, 3, 3, 1], 1)
            wq = (hit_q * on * g.hit
                  * geometry_weight(g.position, g.normal, g.depth, position_q, threshold)
                  * normal_weight(g.normal, normal_q, cos_l))
            num = num + wq * col_q
            den = den + wq
    return num / den
