"""A-SVGF gradient passes (Q2RTX asvgf_gradient_img / asvgf_gradient_atrous): temporal gradients per 3x3
stratum, their a-trous filter at 1/3 resolution, and the antilag factor lambda.

Two gradient sources (``ASVGFParams.forward_gradients`` picks where a sequence has both):

- format v1's ``gradient_samples`` (the paper's and Q2RTX's): per stratum of the previous frame, its brightest
  sample's surface point moved with its object, projected into *this* frame and shaded there with the previous
  random numbers (data_gen/gradient_samples.py). delta = L_new - L_old is a change of shading only; it lands on
  this frame's grid, so lambda needs no reprojection (:func:`forward_gradient_lambda`).
- ``reshade``: the previous frame's rays (same pixel, same random numbers) shaded with the current scene, so
  delta = L(reshade_t) - L(color_{t-1}) on the previous frame's pixel grid (:func:`gradient_lambda`); an object
  that moved is a change there (its ray now hits something else), and a camera move over a static scene is none.
  Per stratum the sample is the pixel brightest in the previous frame (Q2RTX picks the brightest matching pixel).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import Tensor

from ..common.color import luminance
from ..common.gbuffer import Guide
from ..common.reproject import PrevGeometry
from ..common.taps import Padded
from ..common.weights import normal_power

STRATUM = 3


@dataclass(frozen=True)
class GradientChain:
    """What the chain from gradients to lambda reads: the low-res a-trous ``iterations`` and its normal exponent
    ``sigma_n``, the noise ``tolerance`` on |delta|, ``dilate`` (lambda's 3x3 max). A-SVGF fills it from its params
    (:meth:`of_asvgf`), ReLAX's history confidence from its own settings."""

    iterations: int
    sigma_n: Tensor | float
    tolerance: Tensor | float
    dilate: bool

    @classmethod
    def of_asvgf(cls, params) -> "GradientChain":
        return cls(int(params.gradient_iterations), params.sigma_n, params.gradient_tolerance,
                   bool(params.lambda_max_3x3))


def _strata(x: Tensor) -> Tensor:
    """(B, C, H, W) -> (B, C, 9, ceil(H/3), ceil(W/3)): the 9 pixels of each 3x3 stratum (zero-padded)."""
    b, c, h, w = x.shape
    ph, pw = (-h) % STRATUM, (-w) % STRATUM
    x = F.pad(x, (0, pw, 0, ph))
    hh, ww = x.shape[-2] // STRATUM, x.shape[-1] // STRATUM
    x = x.reshape(b, c, hh, STRATUM, ww, STRATUM).permute(0, 1, 3, 5, 2, 4)
    return x.reshape(b, c, STRATUM * STRATUM, hh, ww)


def _pick(s: Tensor, score: Tensor) -> Tensor:
    """(B, C, 9, h3, w3) strata -> (B, C, h3, w3): each stratum's pixel of highest ``score`` (B, 9, h3, w3)."""
    pick = score.argmax(1, keepdim=True)
    # expand_as, not expand(-1, C, ...): the traced ONNX export needs the target shape as a tensor
    return s.gather(2, pick[:, None].expand_as(s[:, :, :1])).squeeze(2)


def sample_gradients(reshade_lum: Tensor, prev_lum: Tensor, prev: PrevGeometry) -> tuple[Tensor, Tensor]:
    """Per stratum: (delta, Delta) of the brightest previous-frame pixel, and its geometry.

    Returns: gradients (B, 2, h3, w3) = (delta = L_re - L_prev, Delta = max(L_re, L_prev)), and the packed
    geometry of the chosen sample (B, 5, h3, w3) = (depth, normal, valid).
    """
    pack = torch.cat([reshade_lum, prev_lum, prev.depth.to(prev_lum.dtype), prev.normal.to(prev_lum.dtype),
                      prev.hit.to(prev_lum.dtype)], 1)
    s = _strata(pack)  # (B, 7, 9, h3, w3)
    inside = _strata(torch.ones_like(prev_lum))[:, 0]  # (B, 9, h3, w3): 0 on padding
    # brightest previous luminance among the stratum's surface pixels (background: no re-shaded surface)
    score = torch.where((inside > 0) & (s[:, 6] > 0), s[:, 1], torch.full_like(s[:, 1], -1.0))
    chosen = _pick(s, score)  # (B, 7, h3, w3)
    l_re, l_prev = chosen[:, 0:1], chosen[:, 1:2]
    grad = torch.cat([l_re - l_prev, torch.maximum(l_re, l_prev)], 1)
    return grad, chosen[:, 2:7]


def filter_gradients(grad: Tensor, geo: Tensor, iterations: int, sigma_n) -> Tensor:
    """A-trous on the low-res gradients: 3x3 taps {0.25, 0.5, 0.25} at step 2^i, weighted by the samples'
    relative depth and normal similarity and validity (no luminance weight: the gradient is the signal)."""
    z, n, valid = geo[:, 0:1], geo[:, 1:4], geo[:, 4:5]
    k = (0.25, 0.5, 0.25)
    for i in range(iterations):
        st = 2 ** i
        pg, pz, pn, pv = Padded(grad * valid, st), Padded(z, st), Padded(n, st), Padded(valid, st)
        num, den = torch.zeros_like(grad), torch.zeros_like(z)
        for j in (-1, 0, 1):
            for ii in (-1, 0, 1):
                dx, dy = ii * st, j * st
                zq = pz.tap(dx, dy)
                w = (k[ii + 1] * k[j + 1] * pv.tap(dx, dy)
                     * torch.exp(-(z - zq).abs() / (0.05 * z.clamp_min(1e-3)))  # ~5% relative depth
                     * normal_power(n, pn.tap(dx, dy), sigma_n))
                if dx == 0 and dy == 0:
                    w = w + (1 - valid) * k[1] * k[1]  # an invalid centre keeps its (zero) value finite
                num = num + w * pg.tap(dx, dy)
                den = den + w
        grad = num / den.clamp_min(1e-8)
    return grad


LAMBDA_FLOOR = 1e-2  # x the frame's mean Delta': Q2RTX's absolute 1e-3 at a mean luminance of 0.1


def antilag_lambda(grad: Tensor, tolerance, dilate: bool) -> Tensor:
    """lambda = clamp(max(0, |delta'| - tolerance) / (Delta' + floor), 0, 1), then its 3x3 max (Q2RTX).

    Q2RTX's floor is an absolute 1e-3, which a scene darker than that never overcomes (lambda stays near 0 however
    its light changes); here it is ``LAMBDA_FLOOR`` x the frame's mean Delta', so lambda does not depend on the
    exposure."""
    delta_max = grad[:, 1:2].clamp_min(0)
    floor = LAMBDA_FLOOR * delta_max.mean((1, 2, 3), keepdim=True) + 1e-30
    lam = ((grad[:, 0:1].abs() - tolerance).clamp_min(0) / (delta_max + floor)).clamp(0, 1)
    if dilate:
        lam = F.max_pool2d(lam, 3, stride=1, padding=1)
    return lam


def to_full_res(lam: Tensor, size: tuple[int, int]) -> Tensor:
    """Nearest (per-stratum) upsampling of (B, 1, h3, w3) to (B, 1, H, W) of the previous frame's grid."""
    h, w = size
    # index_select by pixel // 3, not repeat_interleave: same values, and torch's traced ONNX export of
    # repeat_interleave corrupts other reshapes of the graph (it rewrites a shared -1 constant)
    rows = torch.div(torch.arange(h, device=lam.device), STRATUM, rounding_mode="floor")
    cols = torch.div(torch.arange(w, device=lam.device), STRATUM, rounding_mode="floor")
    return lam.index_select(-2, rows).index_select(-1, cols)


def gradient_lambda(reshade: Tensor, prev_lum: Tensor, prev: PrevGeometry, chain: GradientChain,
                    max_radiance: float) -> Tensor:
    """The whole gradient chain: (B, 1, H, W) lambda on the previous frame's grid."""
    from ..common.color import sanitize_radiance

    l_re = luminance(sanitize_radiance(reshade.to(prev_lum.dtype), max_radiance))
    grad, geo = sample_gradients(l_re, prev_lum, prev)
    grad = filter_gradients(grad, geo, chain.iterations, chain.sigma_n)
    lam = antilag_lambda(grad, chain.tolerance, chain.dilate)
    return to_full_res(lam, prev_lum.shape[-2:])


def forward_gradient_lambda(samples: Tensor, guide: Guide, chain: GradientChain, max_radiance: float) -> Tensor:
    """The chain from format v1's ``gradient_samples`` (B, 3, H, W) = (L_new, L_old, valid): (B, 1, H, W) lambda on
    this frame's grid.

    Per stratum of this frame the landed sample (at most one; none: an invalid stratum the filter fills from its
    neighbours) with this frame's depth and normal at its pixel; gradients (L_new - L_old, max(L_new, L_old)),
    both a-trous filtered (:func:`filter_gradients`), lambda = |delta'| / Delta' (:func:`antilag_lambda`)."""
    dtype = guide.depth.dtype
    lum = samples[:, :2].to(dtype).nan_to_num(0.0, 0.0, 0.0).clamp(0.0, max_radiance)
    valid = (samples[:, 2:3] > 0.5).to(dtype) * guide.hit
    s = _strata(torch.cat([lum, guide.depth, guide.normal, valid], 1))  # (B, 7, 9, h3, w3)
    chosen = _pick(s, s[:, 6])
    l_new, l_old, v = chosen[:, 0:1], chosen[:, 1:2], chosen[:, 6:7]
    grad = torch.cat([l_new - l_old, torch.maximum(l_new, l_old)], 1) * v
    grad = filter_gradients(grad, chosen[:, 2:7], chain.iterations, chain.sigma_n)
    lam = antilag_lambda(grad, chain.tolerance, chain.dilate)
    return to_full_res(lam, samples.shape[-2:])
