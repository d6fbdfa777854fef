"""Supersampled remodulation factors: the albedo (and emission) a filter multiplies back in, averaged over frames.

Why: the 1-spp inputs are jittered, and the references are pixel-area averages. A pixel on an albedo edge (a
checker, a texture, a silhouette) or on an emitter's rim sees one side or the other from frame to frame. The
filters demodulate, denoise the smooth illumination, and remodulate with the factor of *this* frame's sample: the
output keeps that aliasing whatever the filter does (on the val diffuse box 60 % of SVGF's squared error sat within
2 px of the ceiling light; on the disocclusion family's checker wall SVGF scored 18.2 dB). A temporal filter
already follows each surface over frames; here it also accumulates the factors themselves, so they converge to the
pixel's footprint average, as the history of the illumination converges to its mean:

    prev     = bilinear read of the previous accumulated factors at  pixel centre + motion  (off screen: none)
    prev     = clamp(prev, mean +- box_sigma * std of the current 3x3 factors)   (YCoCg; the current pixel inside)
    n        = valid * (n_prev + 1) + (1 - valid)   frames accumulated; valid: the filter's reprojection confidence
    alpha    = max(factor_alpha, 1 / n)
    factors  = lerp(prev, current, alpha)

The count n is the factors' own (the last channel of their state), not the filter's history length: A-SVGF
shrinks its history when the lighting changes, which says nothing about the albedo.

It is TAA (Falcor's alpha 0.1 and colour-box sigma 1) applied to the noise-free factors only, before the
remodulation: the clamp stops ghosts at disocclusions and lets an emitter that switches off go dark at once (its
3x3 box holds only zeros). Static factors are a fixed point, so constant inputs and an exact reference stay as they
are. Not in the SVGF paper, Falcor or NRD, which remodulate with the current frame and leave the aliasing to a TAA
or DLSS pass that follows (rtdenoise.denoise.taa); ``supersample_factors: false`` gives their form.
"""

from __future__ import annotations

import torch
from torch import Tensor

from rtdenoise.resample import finite_motion, warp_previous_output

from .color import rgb_to_ycocg, ycocg_to_rgb
from .taps import box_clamp


def _ycocg(x: Tensor) -> Tensor:
    """Each RGB triple of a packed (B, 3k, H, W) tensor in YCoCg (and back with :func:`_rgb`)."""
    return torch.cat([rgb_to_ycocg(t) for t in x.split(3, 1)], 1)


def _rgb(x: Tensor) -> Tensor:
    return torch.cat([ycocg_to_rgb(t) for t in x.split(3, 1)], 1)


MAX_COUNT = 1024.0  # the count only sets alpha = 1 / n until 1 / n < factor_alpha: any cap above 1 / 0.01 is exact


def fresh_state(factors: Tensor) -> Tensor:
    """The state of factors seen for the first time: the factors and a count of 1."""
    return torch.cat([factors, torch.ones_like(factors[:, :1])], 1)


def supersample_factors(factors: Tensor, previous: Tensor | None, motion: Tensor | None, valid: Tensor,
                        hit: Tensor, alpha, box_sigma) -> tuple[Tensor, Tensor]:
    """Accumulate ``factors`` (B, C, H, W) over frames (module docstring).

    ``previous``: the last call's state (B, C + 1, H, W), or None (first frame, or the scene's channels changed);
    ``motion`` (B, 2, H, W) input pixels, previous minus current position (None: a static view); ``valid``
    (B, 1, H, W) in [0, 1] the filter's reprojection confidence this frame; ``hit`` (B, 1, H, W) 1 on surfaces
    (the box statistics use surface pixels only: background factors are placeholders).

    Returns (factors to remodulate with (B, C, H, W), new state (B, C + 1, H, W): factors and count).
    """
    if previous is None or previous.shape[1] != factors.shape[1] + 1:
        return factors, fresh_state(factors)
    m = torch.zeros_like(factors[:, :2]) if motion is None else finite_motion(motion.to(factors.dtype))
    warped, on = warp_previous_output(previous.to(factors.dtype), m, 1.0, mode="bilinear")
    keep = valid * on * hit  # off screen, rejected by the filter's reprojection, or background: start afresh
    n = keep * (warped[:, -1:].clamp(0, MAX_COUNT - 1) + 1) + (1 - keep)
    # the box in YCoCg (TAA's space): a grey checker's chroma box is tight, so a red object's albedo that slid
    # off it is clamped away although each RGB channel of it lies inside the checker's wide RGB box
    prev = _rgb(box_clamp(_ycocg(warped[:, :-1]), _ycocg(factors), 1, box_sigma, hit))
    a = torch.maximum(1 / n, alpha * torch.ones_like(n))  # alpha: a float or a 0-dim tensor (an ONNX input)
    out = prev + a * (factors - prev)
    return out, torch.cat([out, n], 1)
