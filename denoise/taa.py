"""Temporal anti-aliasing: the engine pass that follows a denoiser (the SVGF paper's pipeline ends with it).

Any method's output can be followed by it (``rtdenoise denoise --taa``, bench rows with ``taa: true``). It is
Falcor's TAA pass (Source/RenderPasses/TAA), written here in torch over (B, C, H, W):

    history  = bicubic read of the previous TAA output at  pixel centre + motion  (off screen: none)
    box      = mean +- color_box_sigma * std of the current 3x3 neighbourhood, per YCoCg channel
    output   = lerp(clamp(history, box), current, alpha)

Why it matters here: the renders' 1-spp inputs are jittered and the references are pixel-area averages, so an
emitter's or an albedo edge's pixels alternate between "hit" and "miss" from frame to frame. A denoiser
remodulates with the current frame's albedo and emission and keeps that aliasing (on the val diffuse box 60 % of
SVGF's squared error sat within 2 pixels of the ceiling light); TAA averages it away, and the clamp keeps it
from ghosting. Measured gains are in docs/DENOISERS.md ("TAA after the denoiser").

Differences from Falcor, each for a reason:
- the clamp works on Karis' reversible tonemap x / (1 + luma(x)) of the HDR colour, so a 1e6 firefly in one
  frame does not own the blend (Falcor clamps linear colour; its input is usually already tonemapped);
- the history is read with PyTorch's bicubic (a = -0.75) instead of Catmull-Rom (a = -0.5), and with the motion
  of the pixel itself, not the longest motion of its 3x3 neighbourhood;
- the clamp box is widened to hold the current pixel, so a static noise-free image is a fixed point;
- the blend's luminance is limited to the brightest pixel of the current 3x3 before the inverse tonemap, whose
  1 / (1 - luma) amplifies a luma that reaches 1 (bicubic overshoot at an emitter's rim);
- no anti-flicker term (Falcor's default has one; not implemented).
At an output size above the input size (upscaling methods) it runs at output size, with the motion vectors
upsampled and scaled: the history then also gathers sub-pixel detail over the jitter sequence.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import Tensor

from rtdenoise.resample import finite_motion, warp_previous_output

from .common.color import luminance, rgb_to_ycocg, ycocg_to_rgb
from .common.params import ParamsBase, knob
from .common.precision import compute_dtype
from .common.taps import box_clamp

NAME = "taa"


@dataclass
class Params(ParamsBase):
    METHOD = "taa"

    alpha: Tensor = knob(0.1, 0.01, 1.0, "blend weight of the current frame (lower: smoother, more lag)",
                         "Falcor TAA 0.1")
    color_box_sigma: Tensor = knob(1.0, 0.0, 15.0, "history is clamped to mean +- this x std of the current 3x3 "
                                   "neighbourhood (YCoCg; lower: less ghosting, more flicker)", "Falcor TAA 1.0")


@dataclass
class State:
    history: Tensor  # (B, 3, H, W) previous TAA output, YCoCg of the reversibly tonemapped colour (finite)


def _tonemap(rgb: Tensor) -> Tensor:
    return rgb / (1 + luminance(rgb))


def _untonemap(t: Tensor) -> Tensor:
    return t / (1 - luminance(t)).clamp_min(1e-6)


def _limit_luma(t: Tensor, ceiling: Tensor) -> Tensor:
    """``t`` (tonemapped) scaled down where its luminance exceeds ``ceiling`` (< 1): the inverse tonemap divides by
    1 - luma, so a luma at or above 1 (a bicubic overshoot at an emitter's rim inside a mean + sigma box that
    reaches above the brightest pixel) would come back up to 1e6 times brighter."""
    lum = luminance(t)
    return t * torch.where(lum > ceiling, ceiling / lum.clamp_min(1e-30), torch.ones_like(lum))


def motion_at(motion: Tensor, size: tuple[int, int]) -> tuple[Tensor, Tensor]:
    """Motion vectors (B, 2, h, w) in input pixels, finite, at ``size`` (W, H) (nearest), and the per-axis
    output/input scale (1, 2, 1, 1) that turns them into output pixels."""
    m = finite_motion(motion)
    h, w = m.shape[-2:]
    scale = torch.tensor([size[0] / w, size[1] / h], dtype=m.dtype).view(1, 2, 1, 1)
    if (w, h) != tuple(size):
        m = F.interpolate(m, size=(size[1], size[0]), mode="nearest")
    return m, scale


def step(color: Tensor, motion: Tensor | None, state: State | None, params: Params) -> tuple[Tensor, State]:
    """One frame of TAA.

    Args:
        color: a denoiser's output (B, 3, H, W), linear HDR, any float dtype (non-finite values are cleaned).
        motion: the frame's motion vectors (B, 2, h, w), input pixels (format v1: previous minus current
            position), or None (a static view).
        state: the previous step's state, None for the first frame (the output is the input).

    Returns:
        (colour (B, 3, H, W) in ``color``'s dtype, new :class:`State`).
    """
    dtype = color.dtype
    work = compute_dtype(dtype)
    big = min(float(torch.finfo(dtype).max), 1e30)
    c = torch.nan_to_num(color.to(work), nan=0.0, posinf=big, neginf=0.0).clamp(0.0, big)
    y = rgb_to_ycocg(_tonemap(c))
    if state is None:
        return c.to(dtype), State(y)
    h, w = c.shape[-2:]
    m, scale = (torch.zeros_like(c[:, :2]), 1.0) if motion is None else motion_at(motion.to(work), (w, h))
    hist, on = warp_previous_output(state.history.to(work), m, scale, mode="bicubic")
    # the box always holds the current pixel: Falcor's variance box can exclude a local extremum, which is then
    # pulled towards its neighbours every frame, even on a static, noise-free image
    hist = box_clamp(hist, y, 1, params.color_box_sigma, torch.ones_like(y[:, :1]))
    a = params.alpha + (1 - params.alpha) * (1 - on)  # no history off screen: take the current frame
    out_t = ycocg_to_rgb(hist + a * (y - hist))
    # no brighter than the brightest pixel of the current 3x3 (the box's own range)
    out_t = _limit_luma(out_t, F.max_pool2d(luminance(_tonemap(c)), 3, stride=1, padding=1))
    out = _untonemap(out_t).clamp(0.0, big)
    return out.to(dtype), State(rgb_to_ycocg(out_t))
