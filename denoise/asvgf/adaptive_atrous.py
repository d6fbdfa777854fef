"""A-SVGF's spatial filter with a per-pixel a-trous level count (1..5) driven by the estimated noise.

Not in the paper, Falcor or Q2RTX (docs/DENOISERS.md, "A-SVGF per-pixel level count"): this project asks for
fewer levels where the variance is low. A pixel p gets n(p) = clamp(ceil(log2(sqrt(var_p) / (target L_p))),
min_levels, levels) levels, since each 5x5 B3 level roughly halves the remaining noise std. Level i then runs *only* on the pixels with n(p) > i: they
are compacted into a list and their 24 taps are gathered by flat index (cost ~ active pixels x taps), while
pixels that stopped keep their value (and are still read as taps by active neighbours).
:func:`dense_masked_level` is the same computation done densely (for tests and the benchmark comparison), and
:func:`dense_adaptive_atrous` the whole adaptive filter that way (the ONNX export).
"""

from __future__ import annotations

import dataclasses
import math

import torch
from torch import Tensor

from ..common.atrous import B3_SPLINE, masked_gaussian3
from ..common.color import luminance
from ..common.gbuffer import Guide
from ..common.weights import EPS, depth_exponent, luminance_exponent, normal_power
from ..svgf.atrous import svgf_level


def level_count(illum: Tensor, variance: Tensor, hit: Tensor, params) -> Tensor:
    """n(p) in [min_levels, levels] (B, 1, H, W) int64; background pixels get 0 (they are never filtered)."""
    lum = luminance(illum).clamp_min(0)
    rel = torch.sqrt(variance.clamp_min(0) + EPS) / (params.target_noise * lum + 1e-4)
    n = torch.ceil(torch.log2(rel.clamp_min(1.0))).clamp(params.min_levels, params.levels)
    return (n * hit).long()


# the columns of a compacted row (:func:`_rows`): name -> channels, in order
ROW = {"illumination": 3, "luminance": 1, "variance": 1, "depth": 1, "depth_width": 1, "normal": 3, "hit": 1,
       "prefiltered_variance": 1}


def _rows(illum: Tensor, variance: Tensor, guide: Guide) -> Tensor:
    """(B*H*W, 12) rows with the :data:`ROW` columns, one per pixel.

    The 3x3 variance prefilter (1 channel, 9 taps) is done densely: it is ~3 % of a level's work, and the
    symmetric luminance weight needs it at the taps too, which are not only active pixels."""
    gvar = masked_gaussian3(variance, guide.hit)
    t = torch.cat([illum, luminance(illum), variance, guide.depth, guide.dz, guide.normal, guide.hit, gvar], 1)
    return t.permute(0, 2, 3, 1).reshape(-1, t.shape[1])


def _columns(rows: Tensor) -> dict[str, Tensor]:
    """The named columns of compacted rows (N, 12) -> {name: (N, C)}."""
    return dict(zip(ROW, rows.split(list(ROW.values()), 1)))


def sparse_level(illum: Tensor, variance: Tensor, guide: Guide, params, level: int, active: Tensor
                 ) -> tuple[Tensor, Tensor]:
    """SVGF level ``level`` computed only at the flat pixel indices ``active`` (1-D int64 into B*H*W).

    The weights are SVGF's (:func:`..svgf.atrous.svgf_weight`: luminance with the 3x3-prefiltered variance,
    depth, normal, hit), computed by the same functions on (N, C) rows instead of (B, C, H, W) images; the same
    centre handling. Returns the full (illumination, variance) with only the active pixels updated.
    """
    b, _, h, w = illum.shape
    step = 2 ** level
    rows = _rows(illum, variance, guide)
    bi = active // (h * w)
    y = (active // w) % h
    x = active % w

    def at(dx: int, dy: int) -> tuple[dict[str, Tensor], Tensor]:
        qx, qy = x + dx, y + dy
        ok = (qx >= 0) & (qx < w) & (qy >= 0) & (qy < h)
        q = bi * (h * w) + qy.clamp(0, h - 1) * w + qx.clamp(0, w - 1)
        return _columns(rows.index_select(0, q)), ok.to(rows.dtype)[:, None]

    c, _ = at(0, 0)
    k = B3_SPLINE
    kc = k[2] * k[2]
    num = kc * c["illumination"]
    den = torch.full_like(c["prefiltered_variance"], kc)
    vnum = kc * kc * c["variance"]
    for j in range(-2, 3):
        for i in range(-2, 3):
            if i == 0 and j == 0:
                continue
            dx, dy = i * step, j * step
            r, ok = at(dx, dy)
            vq = r["prefiltered_variance"] if params.symmetric_luminance_weight else None
            e = (luminance_exponent(c["luminance"], r["luminance"], params.sigma_l, c["prefiltered_variance"], vq)
                 + depth_exponent(c["depth"], r["depth"], params.sigma_z, c["depth_width"], math.hypot(dx, dy)))
            nd = normal_power(c["normal"], r["normal"], params.sigma_n)
            kw = k[i + 2] * k[j + 2] * torch.exp(-e) * nd * r["hit"] * c["hit"] * ok
            num = num + kw * r["illumination"]
            den = den + kw
            vnum = vnum + kw * kw * r["variance"]
    new_rows = torch.cat([num / den, vnum / (den * den)], 1)  # (N, 4)
    flat = torch.cat([illum, variance], 1).permute(0, 2, 3, 1).reshape(-1, 4)
    flat = flat.index_copy(0, active, new_rows.to(flat.dtype))
    illum_out, variance_out = flat.reshape(b, h, w, 4).permute(0, 3, 1, 2).split([3, 1], 1)
    return illum_out.contiguous(), variance_out.contiguous()


def dense_masked_level(illum: Tensor, variance: Tensor, guide: Guide, params, level: int, mask: Tensor
                       ) -> tuple[Tensor, Tensor]:
    """The same level computed everywhere and kept where ``mask`` (B, 1, H, W bool): no work saved."""
    fi, fv = svgf_level(illum, variance, guide, params, level)
    return torch.where(mask, fi, illum), torch.where(mask, fv, variance)


def dense_adaptive_atrous(illum: Tensor, variance: Tensor, guide: Guide, params, counts: Tensor,
                          feedback_level: int) -> tuple[Tensor, Tensor]:
    """:func:`adaptive_atrous` with per-pixel ``counts`` and no data-dependent shapes or host-side tests (what the
    ONNX export runs): every level is computed for all pixels and kept where counts > i (:func:`dense_masked_level`,
    with stopped pixels masked out as taps exactly as there). Levels after the last active one are identities, as
    the early exit leaves them; where no pixel reaches ``feedback_level`` the history gets the unfiltered input,
    which is what that early exit feeds back. Returns (filtered, feedback)."""
    initial = feedback = illum
    for i in range(int(params.levels)):
        mask = counts > i
        g = dataclasses.replace(guide, hit=guide.hit * mask.to(guide.hit.dtype))
        illum, variance = dense_masked_level(illum, variance, g, params, i, mask)
        if i == feedback_level:
            feedback = torch.where(mask.any(), illum, initial)
    return illum, feedback


def adaptive_atrous(illum: Tensor, variance: Tensor, guide: Guide, params, counts: Tensor | None,
                    feedback_level: int) -> tuple[Tensor, Tensor, dict]:
    """Run levels 0..levels-1, level i on pixels with counts > i (all hit pixels when counts is None).

    Per level, the active pixels are computed compacted (:func:`sparse_level`) when they are fewer than
    ``params.sparse_below`` of the hit pixels; above that, gathering by index costs more than the dense shifted
    views it saves, so the level runs densely and is kept only where active (same result, see the tests).

    Returns (filtered, feedback, stats) with stats = {pixel_levels: pixel-levels the filter asked for,
    computed_pixel_levels: those actually computed, full_pixel_levels: what fixed ``levels`` computes,
    sparse_levels: how many levels ran compacted}.
    """
    levels = int(params.levels)
    feedback = illum
    hits = int(guide.hit.sum())
    asked = computed = sparse = 0
    for i in range(levels):
        if counts is None:
            illum, variance = svgf_level(illum, variance, guide, params, i)
            asked += hits
            computed += hits
        else:
            mask = counts > i
            active = torch.nonzero(mask.reshape(-1)).squeeze(1)
            n = int(active.numel())
            if n == 0:
                break
            asked += n
            # a stopped pixel is no longer a tap either: were it still read, its energy would stay where it is
            # *and* be spread to the active neighbours that average it in (measured: +10 % on room_x1 with
            # target_noise 0.5); active pixels exchange only among themselves, as a full a-trous level does
            g = dataclasses.replace(guide, hit=guide.hit * mask.to(guide.hit.dtype))
            if n < params.sparse_below * max(hits, 1):
                illum, variance = sparse_level(illum, variance, g, params, i, active)
                computed += n
                sparse += 1
            else:
                illum, variance = dense_masked_level(illum, variance, g, params, i, mask)
                computed += hits
        if i == feedback_level:
            feedback = illum
    return illum, feedback, {"pixel_levels": asked, "computed_pixel_levels": computed,
                             "full_pixel_levels": hits * levels, "sparse_levels": sparse}
