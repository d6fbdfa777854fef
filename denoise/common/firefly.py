"""Firefly clamp on the input, before anything reaches a history: every classical method runs it in its
demodulation (SVGF, A-SVGF, the cross-bilateral through :func:`..modulation.demodulate`, ReLAX per signal).

A 1-spp sample that found a small bright light carries far more energy than its neighbourhood can explain. A
temporal filter puts it into its history and its moments (the variance then opens the luminance weights around
it), and the a-trous levels spread it over their whole footprint: 20 samples of 1e6 changed 80-90 % of a 64x64
frame. The clamp keeps it local: a pixel's luminance is limited to ``ratio`` x the third brightest of its 24
neighbours (5x5, surfaces only, the centre excluded), the colour scaled down with it. Not the brightest, and not
the 3x3: with NRD's form (the 3x3 maximum) two adjacent fireflies kept each other (ReLAX: 30 % of a frame
changed), and the third of 24 follows the upper tail of the 1-spp samples more closely than the second of 8
(bilateral on val 1x: +0.26 dB against -0.5 dB at the same test margin). NRD's RELAX_AntiFirefly also runs after
the temporal pass, on the accumulated signal, where the firefly already sits in the history.

The callers scale ``ratio`` by the declared samples per pixel: a converged render's sharp highlights are detail.
The temporal filters raise the bound to their reprojected history's mean + ``firefly_sigma`` std where that is
higher (:func:`history_bound`): a sample the pixel's own past makes plausible is kept, which is most of what the
clamp would otherwise cost them (docs/DENOISERS.md "Firefly clamp"). Both bounds are products and maxima of tensor
knobs, so tuning reaches them. Where most of a pixel's neighbours are black (fewer than ``SPARSE_LIT`` of the 24 lit: a room lit by sparse 1-spp
samples, 14-18 % of the pixels lit in the real-scene split's dining-room and classroom), the neighbours say nothing
about a lit sample: the third brightest is 0 and the bound clipped the light itself (SVGF kept 0.66 of the
dining-room's energy). There the bound is at least ``ratio`` x ``SPARSE_MEAN`` x the frame's mean luminance after the
neighbour clamp (robust: the fireflies the neighbour clamp removed do not raise it), so a sample of plausible
magnitude for its frame is kept and a 1e6 one is still cut to a few tens of the mean. ``ratio`` 1e6 turns the
clamp off everywhere (docs/DENOISERS.md "Firefly clamp").
"""

from __future__ import annotations

import torch
from torch import Tensor

from .color import luminance
from .taps import Padded, box_sum


RADIUS = 2  # the 5x5 neighbourhood
RANK = 3  # its third brightest: two more fireflies nearby do not keep a third (20 per 64x64 frame: 0.3 per 5x5)
# A neighbourhood is sparse below this lit (luminance > 0) share of its 24 neighbours; there a sample is kept up to
# ratio x SPARSE_MEAN x the frame's robust mean. Measured (SVGF, real-scene dining-room / classroom 1x and val
# glossy_gallery / small_lights 1x; docs/DENOISERS.md "Firefly clamp"): energy 0.66 / 0.81 -> 0.99 / 1.00, the
# dense val scenes unchanged; a share of 0.75 or a frame-wide floor without the test cost glossy_gallery 0.04-0.28 dB
# and let the bilateral spread 20 injected 1e6 fireflies over 18 % of a 64x64 frame.
SPARSE_LIT = 0.5
SPARSE_MEAN = 32.0
# The kept excess (``keep_window``, every classical method) is spread over the (2 KEEP_SPREAD + 1)^2 = 7x7 box; the
# window's default and its measurement: common/params.py FIREFLY_KEEP_WINDOW, docs/DENOISERS.md "Firefly clamp".
KEEP_SPREAD = 3


def neighbour_bound(lum: Tensor) -> tuple[Tensor, Tensor]:
    """(the third largest (``RANK``) of the 24 neighbours (5x5, the centre excluded) of each pixel of ``lum``
    (B, 1, H, W), the share of them that is lit (> 0)), zeros outside the image.

    A running top three over the taps, 5 elementwise max/min per tap: the same value as sorting the 24 taps
    (:func:`reference_neighbour_bound`, the reference), without the (B, 24, H, W) copy and the topk (340 ms at
    1280x720 on one CPU thread, this 60 ms; under torch.compile it fuses into one loop)."""
    assert RANK == 3
    p = Padded(lum, RADIUS)
    first = second = third = torch.full_like(lum, float("-inf"))
    lit = torch.zeros_like(lum)
    for j in range(-RADIUS, RADIUS + 1):
        for i in range(-RADIUS, RADIUS + 1):
            if i or j:
                x = p.tap(i, j)
                third = torch.maximum(third, torch.minimum(second, x))
                second = torch.maximum(second, torch.minimum(first, x))
                first = torch.maximum(first, x)
                lit = lit + (x > 0).to(lum.dtype)
    return third, lit / 24


def reference_neighbour_bound(lum: Tensor) -> tuple[Tensor, Tensor]:
    """:func:`neighbour_bound` by sorting the 24 stacked taps (topk): the reference form."""
    p = Padded(lum, RADIUS)
    taps = torch.cat([p.tap(i, j) for j in range(-RADIUS, RADIUS + 1) for i in range(-RADIUS, RADIUS + 1)
                      if i or j], 1)
    return taps.topk(RANK, dim=1).values[:, RANK - 1:RANK], (taps > 0).to(lum.dtype).mean(1, keepdim=True)


def sparse_floor(lum: Tensor, lit: Tensor, local_bound: Tensor, hit: Tensor) -> Tensor:
    """``SPARSE_MEAN`` x the mean surface luminance of the frame clipped to ``local_bound`` (per batch item), where
    fewer than ``SPARSE_LIT`` of the pixel's 24 neighbours are lit (``lit``: their share), else 0."""
    # summed in float32: a 720p frame's sum overflows fp16
    clipped = (torch.minimum(lum, local_bound) * hit).float()
    mean = (clipped.sum((2, 3), keepdim=True) / hit.float().sum((2, 3), keepdim=True).clamp_min(1.0)).to(lum.dtype)
    return torch.where(lit < SPARSE_LIT, SPARSE_MEAN * mean, torch.zeros_like(lum))


def history_bound(moments: Tensor, confidence: Tensor, sigma_scale: Tensor | float) -> Tensor:
    """mean + ``sigma_scale`` x std of the reprojected luminance moments (B, 2, H, W) = (L, L^2) where the history
    is valid (``confidence`` > 0), else 0: how bright this pixel's own past says a sample may be."""
    mean = moments[:, :1].clamp_min(0)
    std = (moments[:, 1:2] - mean * mean).clamp_min(0).add(1e-12).sqrt()
    return torch.where(confidence > 0, mean + sigma_scale * std, torch.zeros_like(mean))


def clamp_fireflies(signal: Tensor, hit: Tensor, ratio: Tensor | float, floor: Tensor | None = None,
                    keep_window: float = 0.0, spread: int = KEEP_SPREAD) -> Tensor:
    """``signal`` (B, 3, H, W), radiance >= 0, with each surface pixel's luminance limited to ``ratio`` x the
    third brightest of its 24 surface neighbours, or ``ratio`` x ``SPARSE_MEAN`` x the frame's robust mean where
    the neighbours are mostly black (module docstring), or to ``floor`` (B, 1, H, W) where that is higher (a
    temporal filter's :func:`history_bound`: a sample its own history makes plausible is kept, so a small light's
    sparse bright samples still converge). Background (``hit`` 0) is left as it is.

    ``keep_window`` > 0: a sample clipped by at most ``keep_window`` x its bound keeps its excess, spread evenly
    over the surface pixels of its (2 ``spread`` + 1)^2 box (:func:`spread_excess`), so the frame's energy is kept
    where a rare bright sample is light (a refracted caustic); the excess of a sample above that (a firefly) is
    dropped as before.

    >>> x = torch.ones(1, 3, 7, 7); x[..., 3, 3] = 1e6
    >>> float(clamp_fireflies(x, torch.ones(1, 1, 7, 7), 4.0)[0, 0, 3, 3])
    4.0
    """
    lum = luminance(signal) * hit
    third, lit = neighbour_bound(lum)
    # a tensor knob is cast, not wrapped: torch.as_tensor would be a constant in a traced (ONNX) graph
    r = ratio.to(signal.dtype) if isinstance(ratio, Tensor) else ratio
    local = r * third
    bound = torch.maximum(local, r * sparse_floor(lum, lit, local, hit))
    if floor is not None:
        bound = torch.maximum(bound, floor.to(bound.dtype))
    scale = torch.where((lum > bound) & (hit > 0), bound / lum.clamp_min(1e-30), torch.ones_like(lum))
    if keep_window <= 0:
        return signal * scale
    kept = ((lum > bound) & (lum <= keep_window * bound)).to(signal.dtype)
    return signal * scale + spread_excess(signal * (1 - scale) * kept, hit, spread)


def spread_excess(excess: Tensor, hit: Tensor, radius: int) -> Tensor:
    """Each surface pixel's ``excess`` (B, C, H, W) shared evenly among the surface pixels of its (2r+1)^2 box: the
    sum over the frame's surfaces is unchanged (zeros outside the image and on the background)."""
    n = box_sum(hit, radius).clamp_min(1.0)
    return box_sum(excess * hit / n, radius) * hit
