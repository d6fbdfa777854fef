"""The edge-avoiding a-trous wavelet level (Dammertz et al. 2010) that SVGF, A-SVGF and ReLAX all iterate.

One level at step s visits the taps offset by s * (i, j) for the separable kernel ``kernel_1d`` (centred), each
as a shifted view (:mod:`taps`). The method supplies ``weight(dx, dy, view)``: the edge-stopping weight of
the tap, given a function returning the shifted view of any tensor it registered. The centre tap keeps its
kernel weight with edge weight 1 (Falcor initialises the sums with the centre): a filter that zeroes or drops
its centre tap loses energy (Falcor SVGFAtrous.ps.slang starts both sums at the centre).
"""

from __future__ import annotations

from typing import Callable

from torch import Tensor

from .taps import Padded

# B3 spline, offsets -2..2 (SVGF paper and Falcor: {1, 2/3, 1/6} after dividing by 3/8)
B3_SPLINE = (1 / 16, 1 / 4, 3 / 8, 1 / 4, 1 / 16)
# NRD RELAX_Atrous: 3x3 gaussian, centre 0.44198, sides 0.27901
GAUSS3_NRD = (0.27901, 0.44198, 0.27901)
# Falcor SVGF variance prefilter: 3x3 gaussian (1/4 centre, 1/8 edges, 1/16 corners)
GAUSS3_VARIANCE = (0.25, 0.5, 0.25)


class Views:
    """Shifted views of the guide tensors a weight function reads, padded once per level."""

    def __init__(self, tensors: dict[str, Tensor], radius: int):
        self.p = {k: Padded(v, radius) for k, v in tensors.items()}
        self.centre = tensors

    def __call__(self, name: str, dx: int, dy: int) -> Tensor:
        return self.p[name].tap(dx, dy)


def atrous_level(signal: Tensor, variance: Tensor | None, step: int, kernel_1d: tuple[float, ...],
                 views: Views, weight: Callable[[int, int, Views], Tensor]) -> tuple[Tensor, Tensor | None]:
    """One a-trous level: sum_q k_q w_q x_q / sum_q k_q w_q; variance as sum (k w)^2 var_q / (sum k w)^2.

    Args:
        signal: (B, C, H, W) to filter. variance: (B, 1, H, W) carried along (SVGF) or None.
        step: tap spacing 2^level. kernel_1d: odd-length separable kernel.
        views: shifted views of the guides (radius >= step * len(kernel_1d) // 2).
        weight: edge-stopping weight (B, 1, H, W) of the tap at (dx, dy) pixels; 0 where it must not mix.

    Returns:
        (filtered (B, C, H, W), filtered variance (B, 1, H, W) or None).
    """
    half = len(kernel_1d) // 2
    kc = kernel_1d[half] * kernel_1d[half]
    ps = Padded(signal, step * half)
    pv = Padded(variance, step * half) if variance is not None else None
    num = kc * signal
    den = signal.new_full(signal[:, :1].shape, kc)
    vnum = kc * kc * variance if variance is not None else None
    for j in range(-half, half + 1):
        for i in range(-half, half + 1):
            if i == 0 and j == 0:
                continue
            dx, dy = i * step, j * step
            kw = kernel_1d[i + half] * kernel_1d[j + half] * weight(dx, dy, views)
            num = num + kw * ps.tap(dx, dy)
            den = den + kw
            if pv is not None:
                vnum = vnum + kw * kw * pv.tap(dx, dy)
    out = num / den
    return out, (vnum / (den * den) if pv is not None else None)


def masked_gaussian3(x: Tensor, mask: Tensor) -> Tensor:
    """3x3 gaussian (Falcor's variance prefilter kernel) over pixels where mask > 0, renormalised."""
    k = GAUSS3_VARIANCE
    px, pm = Padded(x * mask, 1), Padded(mask, 1)
    num = x.new_zeros(x.shape)
    den = x.new_zeros(mask.shape)
    for j in (-1, 0, 1):
        for i in (-1, 0, 1):
            w = k[i + 1] * k[j + 1]
            num = num + w * px.tap(i, j)
            den = den + w * pm.tap(i, j)
    return num / den.clamp_min(1e-8)
