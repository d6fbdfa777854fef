"""Bring a filtered input-size image to the sequence's output size (classical methods filter at input size)."""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor

from rtdenoise.camera import pixel_centres


def upscales(x: Tensor, output_size: tuple[int, int] | None) -> bool:
    """Whether ``output_size`` (W, H) differs from the size of ``x`` (B, C, H, W)."""
    return output_size is not None and tuple(output_size) != (x.shape[-1], x.shape[-2])


def size_ratio(num: tuple, den: tuple, like: Tensor) -> Tensor:
    """(num_W / den_W, num_H / den_H) as a (1, 2, 1, 1) tensor in ``like``'s dtype. Sizes are Python ints, or
    0-dim tensors while an ONNX trace records them (then the ratio is recorded too, not frozen)."""
    if any(isinstance(v, Tensor) for v in (*num, *den)):
        return torch.stack([num[0] / den[0], num[1] / den[1]]).to(like).view(1, 2, 1, 1)
    return torch.tensor([num[0] / den[0], num[1] / den[1]], dtype=like.dtype, device=like.device).view(1, 2, 1, 1)


def to_output_size(x: Tensor, output_size: tuple[int, int] | None, jitter: Tensor | None = None,
                   deringing: bool = True) -> Tensor:
    """Bicubic resampling of (B, C, h, w) to output_size (W, H), jitter-aware; identity at equal size.

    Input pixel i was sampled at i + 0.5 + jitter (format v1), output pixel o sits at (o + 0.5) / scale in input
    pixels, so the output reads the input at buffer index (o + 0.5) / scale - 0.5 - jitter: a plain resize would
    shift the image by the jitter every frame (flicker of up to half an input pixel). Bicubic (a = -0.75,
    PyTorch's) overshoots at edges: with ``deringing`` each output pixel is clamped to the min and max of the 2x2
    input pixels around its read position (the bilinear footprint; image scalers' anti-ringing), so an edge
    keeps its bicubic sharpness without the over- and undershoot beside it (docs/DENOISERS.md "Upsampling
    without ringing"); in any case the result is clamped at 0: radiance is never negative.
    """
    h, w = x.shape[-2:]
    if not upscales(x, output_size):
        return x
    ow, oh = output_size
    o = pixel_centres((ow, oh), dtype=x.dtype)  # (1, 2, oh, ow), o + 0.5
    src = o * size_ratio((w, h), (ow, oh), x) - 0.5
    if jitter is not None:
        src = src - jitter.to(x.dtype).view(-1, 2, 1, 1)
    # grid_sample (align_corners=False) maps buffer index i to ((i + 0.5) / n) * 2 - 1
    gx = (src[:, 0] + 0.5) / w * 2 - 1
    gy = (src[:, 1] + 0.5) / h * 2 - 1
    grid = torch.stack([gx, gy], -1).expand(x.shape[0], -1, -1, -1)
    y = F.grid_sample(x, grid, mode="bicubic", padding_mode="border", align_corners=False)
    if deringing:
        # per input pixel the min / max over it and its right, lower and lower-right neighbours (the border
        # repeated), read nearest at the pixel left of and above each read position
        padded = F.pad(x, (0, 1, 0, 1), mode="replicate")
        lo, hi = -F.max_pool2d(-padded, 2, 1), F.max_pool2d(padded, 2, 1)
        corner = torch.stack([(torch.floor(src[:, 0]) + 0.5) / w * 2 - 1, (torch.floor(src[:, 1]) + 0.5) / h * 2 - 1],
                             -1).expand(x.shape[0], -1, -1, -1)
        box = F.grid_sample(torch.cat([lo, hi], 1), corner, mode="nearest", padding_mode="border",
                            align_corners=False)
        c = x.shape[1]
        y = torch.minimum(torch.maximum(y, box[:, :c]), box[:, c:])
    return y.clamp_min(0)
