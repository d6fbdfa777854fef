"""Image-quality metrics of rtdenoise, all on (B, 3, H, W) linear HDR tensors; per-image results are (B,).

- PSNR, SSIM: on display values: Reinhard x/(1+x) per channel, then the sRGB encoding (range [0, 1]).
  SSIM is kornia's (11x11 gaussian window, sigma 1.5).
- relMSE: mean((x - r)^2 / (r^2 + 0.01)) on linear HDR (per channel, then averaged).
- HDR-FLIP: NVIDIA's ``flip_evaluator`` on linear HDR, reference first (lower is better).
- Temporal error: mean |(out_t - out_{t-1}) - (ref_t - ref_{t-1})| on display values (flicker that the
  reference does not have; 0 on frame 0).

Non-finite input values are mapped to 0 (NaN, -Inf) or a large finite value (+Inf) before scoring, so a
method that emits NaN gets a bad score instead of a NaN mean.
"""

from __future__ import annotations

import kornia
import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor

RELMSE_EPS = 0.01


def sanitize(x: Tensor) -> Tensor:
    """NaN -> 0, -Inf -> 0, +Inf -> 1e6; half/bfloat16 promoted to float32, float64 kept (gradient checks)."""
    x = x if x.dtype == torch.float64 else x.float()
    return torch.nan_to_num(x, nan=0.0, posinf=1e6, neginf=0.0)


def srgb_encode(y: Tensor) -> Tensor:
    """Linear [0, 1] -> sRGB-encoded [0, 1] (IEC 61966-2-1)."""
    y = y.clamp(0, 1)
    return torch.where(y <= 0.0031308, 12.92 * y, 1.055 * y.clamp_min(0.0031308).pow(1 / 2.4) - 0.055)


def tonemap(x: Tensor) -> Tensor:
    """HDR linear -> display [0, 1]: x/(1+x) per channel (negative clamped to 0), then sRGB encoding."""
    x = sanitize(x).clamp_min(0)
    return srgb_encode(x / (1 + x))


def mse(x: Tensor, y: Tensor) -> Tensor:
    return ((x - y) ** 2).flatten(1).mean(1)


def psnr(x: Tensor, ref: Tensor) -> Tensor:
    """PSNR in dB on tonemapped images (peak 1). Identical images give +inf."""
    m = mse(tonemap(x), tonemap(ref)).double()
    return (10 * torch.log10(1.0 / m)).float()


def ssim(x: Tensor, ref: Tensor, window: int = 11) -> Tensor:
    """Mean SSIM on tonemapped images (kornia.metrics.ssim); the window shrinks for images smaller than it."""
    w = min(window, x.shape[-1], x.shape[-2])
    w = w if w % 2 == 1 else w - 1
    return kornia.metrics.ssim(tonemap(x), tonemap(ref), max(w, 1), max_val=1.0).flatten(1).mean(1)


def relmse(x: Tensor, ref: Tensor) -> Tensor:
    """Relative MSE on linear HDR: mean((x - r)^2 / (r^2 + 0.01))."""
    x, r = sanitize(x), sanitize(ref)
    return (((x - r) ** 2) / (r**2 + RELMSE_EPS)).flatten(1).mean(1)


def flip(x: Tensor, ref: Tensor, dynamic_range: str = "HDR") -> Tensor:
    """Mean FLIP error per image with NVIDIA's flip_evaluator (reference first); HDR on linear values."""
    import flip_evaluator

    out = []
    for xi, ri in zip(sanitize(x).clamp_min(0), sanitize(ref).clamp_min(0)):
        if dynamic_range == "LDR":
            xi, ri = tonemap(xi[None])[0], tonemap(ri[None])[0]
        ref_np = np.ascontiguousarray(ri.permute(1, 2, 0).numpy(), dtype=np.float32)
        test_np = np.ascontiguousarray(xi.permute(1, 2, 0).numpy(), dtype=np.float32)
        _, mean, _ = flip_evaluator.evaluate(ref_np, test_np, dynamic_range, applyMagma=False)
        out.append(float(mean))
    return torch.tensor(out)


def temporal_error(out_t: Tensor, out_prev: Tensor, ref_t: Tensor, ref_prev: Tensor) -> Tensor:
    """Mean |(out_t - out_{t-1}) - (ref_t - ref_{t-1})| on tonemapped frames."""
    d = (tonemap(out_t) - tonemap(out_prev)) - (tonemap(ref_t) - tonemap(ref_prev))
    return d.abs().flatten(1).mean(1)


def mean_radiance(x: Tensor) -> Tensor:
    """Mean linear radiance of each frame (non-finite values as 0): the numerator and denominator of ``energy``."""
    return sanitize(x).flatten(1).mean(1)


METRICS = ("psnr", "ssim", "relmse", "flip", "temporal", "energy")
# energy = mean output / mean reference (linear HDR): best at 1, so neither higher nor lower is better
HIGHER_IS_BETTER = {"psnr": True, "ssim": True, "relmse": False, "flip": False, "temporal": False}


def frame_metrics(x: Tensor, ref: Tensor, prev: tuple[Tensor, Tensor] | None = None, with_flip: bool = True) -> dict[str, float]:
    """All metrics of one (1, 3, H, W) frame; ``prev`` = (previous output, previous reference) for the temporal term."""
    m = {
        "psnr": psnr(x, ref).item(),
        "ssim": ssim(x, ref).item(),
        "relmse": relmse(x, ref).item(),
        "temporal": 0.0 if prev is None else temporal_error(x, prev[0], ref, prev[1]).item(),
        "mean_output": mean_radiance(x).item(),
        "mean_reference": mean_radiance(ref).item(),
    }
    m["energy"] = m["mean_output"] / m["mean_reference"] if m["mean_reference"] > 0 else float("nan")
    if with_flip:
        m["flip"] = flip(x, ref).item()
    return m


# --- region metrics: where an artefact sits, not how large the mean error is -----------------------------------
# Masks come from the input G-buffers, nearest-upsampled to output size (2x: each input pixel covers 2x2 output px).

def _dilate(mask: Tensor, radius: int) -> Tensor:
    return F.max_pool2d(mask.float(), 2 * radius + 1, 1, radius) > 0 if radius > 0 else mask


def _erode(mask: Tensor, radius: int) -> Tensor:
    return ~_dilate(~mask, radius)


def _to_output(x: Tensor, size: tuple[int, int]) -> Tensor:
    return x if tuple(x.shape[-2:]) == tuple(size) else F.interpolate(x.float(), size=size, mode="nearest")


def emitter_edge_masks(emission: Tensor, size: tuple[int, int], radius: int = 3) -> tuple[Tensor, Tensor]:
    """(band, rest) boolean masks (B, 1, H, W) at output ``size``: ``band`` = pixels within ``radius`` px of an
    emitter's edge (either side; an emitter = emission luminance > 0), ``rest`` = pixels farther than ``radius``
    from every emitter."""
    lum = sanitize(emission).mean(1, keepdim=True)
    m = _to_output(lum, size) > 0
    near = _dilate(m, radius)
    return near & ~_erode(m, radius), ~near


def geometry_edge_mask(depth: Tensor, size: tuple[int, int], object_id: Tensor | None = None,
                       rel_depth: float = 0.1, radius: int = 1) -> Tensor:
    """Pixels (B, 1, H, W) at output ``size`` within ``radius`` px of a depth discontinuity (relative depth step
    > ``rel_depth`` to a 4-neighbour, sky = depth 0 or non-finite counting as far) or an object-id change."""
    z = torch.nan_to_num(depth.float(), nan=0.0, posinf=0.0, neginf=0.0)
    z = torch.where(z > 0, z, torch.full_like(z, 1e9))
    e = torch.zeros_like(z, dtype=torch.bool)
    for a, b, dim in ((z[..., 1:, :], z[..., :-1, :], -2), (z[..., :, 1:], z[..., :, :-1], -1)):
        step = (a - b).abs() > rel_depth * torch.minimum(a, b)
        if object_id is not None:
            o = object_id.float()
            oa, ob = (o[..., 1:, :], o[..., :-1, :]) if dim == -2 else (o[..., :, 1:], o[..., :, :-1])
            step = step | (oa != ob)
        pad = (0, 0, 0, 1) if dim == -2 else (0, 1, 0, 0)
        e = e | F.pad(step, pad) | F.pad(step, (pad[1], pad[0], pad[3], pad[2]))
    return _dilate(_to_output(e, size) > 0, radius)


def chroma_error(x: Tensor, ref: Tensor, floor: float = 0.02) -> Tensor:
    """Per pixel (B, 1, H, W): L1 distance of the tonemapped chromaticities rgb / (r + g + b + floor): a coloured
    outline (a cyan edge on a grey stair) is large here whatever its brightness; near-black pixels weigh little."""
    a, b = tonemap(x), tonemap(ref)
    ca = a / (a.sum(1, keepdim=True) + floor)
    cb = b / (b.sum(1, keepdim=True) + floor)
    return (ca - cb).abs().sum(1, keepdim=True)


def squared_error(x: Tensor, ref: Tensor) -> Tensor:
    """Per pixel (B, 1, H, W) squared error of the tonemapped frames (the PSNR's)."""
    return (tonemap(x) - tonemap(ref)).pow(2).mean(1, keepdim=True)


def region_sums(err: Tensor, inside: Tensor, outside: Tensor) -> tuple[float, float, float, float]:
    """(sum of err inside, pixels inside, sum outside, pixels outside): summed over frames, a ratio of means."""
    i, o = inside.to(err.dtype), outside.to(err.dtype)
    return float((err * i).sum()), float(i.sum()), float((err * o).sum()), float(o.sum())
