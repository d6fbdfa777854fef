"""ReLAX pass 4 (NRD RELAX_HistoryClamping): clamp the slow history into the fast history's 5x5 YCoCg box, then
antilag: accelerate both histories toward this frame's input where the clamp acted, reset them partly where the
slow history leaves this frame's 5x5 statistics, and keep the moments' variance through it (2nd-moment correction).
"""

from __future__ import annotations

import torch
from torch import Tensor

from ..common.color import luminance, rgb_to_ycocg, ycocg_to_rgb
from ..common.taps import box_mean
from .pack import fast, history, moments, pack, slow

# NRD RELAX_ANTILAG_ACCELERATION_AMOUNT_SCALE: accelerationAmount in [0, 1] times this is the step in luminance
ACCELERATION_SCALE = 10.0
# NRD scales the specular antilag down: its reprojection already rejects history by other heuristics
SPECULAR_ACCELERATION = 0.33
SPECULAR_RESET = 0.5


def history_clamp(packed: Tensor, noisy: Tensor, hit: Tensor, params, specular: bool = False) -> Tensor:
    """Clamp and antilag one signal's packed history (B, 9, H, W); ``noisy`` (B, 3, H, W) is this frame's input
    to the temporal pass (NRD gIn_DiffNoisy / gIn_SpecNoisy), ``hit`` (B, 1, H, W) the surface mask.

    1. slow' = clamp(slow, mean -+ k sigma) of the fast history over 5x5 (YCoCg, k = ``clamp_sigma_scale``);
       the box always holds the pixel's own fast value (else an edge pixel is clamped with no history at all).
    2. acceleration: both histories step toward the 5x5 input mean by min(D, |mean - fast|) (luminance), D =
       10 ``antilag_acceleration`` |fast - slow| x the share of (fast - slow) the clamp removed (luma).
    3. reset: both histories lerp toward this pixel's input by ``antilag_reset`` max(0, |L_slow - L_mean| -
       s sigma_spatial - t sigma_temporal) / (max(L_slow, L_mean) + s sigma_spatial + t sigma_temporal),
       sigma_spatial the fast history's 5x5 luma sigma, sigma_temporal the input's 5x5 luminance sigma.
    4. the moments (L, L^2) shift with the luminance of the colour they follow (slow or fast:
       ``moments_at_slow_rate``) and keep their variance m2 - m1^2 (NRD: m2 += L_out^2 - L_in^2).

    Pixels with h <= ``history_fix_frames`` (NRD historyFixFrameNum) were just rebuilt by the history fix:
    slow' = fast, no acceleration (NRD).
    """
    slow_in, fast_in, h = slow(packed), fast(packed), history(packed)
    slow_ycc, fast_ycc = rgb_to_ycocg(slow_in), rgb_to_ycocg(fast_in)
    box_mu = box_mean(fast_ycc, 2, hit)
    box_sigma = torch.sqrt((box_mean(fast_ycc * fast_ycc, 2, hit) - box_mu * box_mu).clamp_min(0) + 1e-12)
    lo = torch.minimum(box_mu - params.clamp_sigma_scale * box_sigma, fast_ycc)
    hi = torch.maximum(box_mu + params.clamp_sigma_scale * box_sigma, fast_ycc)
    clamped_ycc = torch.minimum(torch.maximum(slow_ycc, lo), hi)
    young = h <= int(params.history_fix_frames) + 0.5
    out_slow = torch.where(young, fast_in, ycocg_to_rgb(clamped_ycc).clamp_min(0))

    accel, reset = params.antilag_acceleration, params.antilag_reset
    if specular:
        accel, reset = accel * SPECULAR_ACCELERATION, reset * SPECULAR_RESET
    noisy_mean = box_mean(noisy, 2, hit)
    # acceleration: the share of the way from slow to fast that the clamp moved the slow history (luma), 1 if young
    moved, span = clamped_ycc[:, :1] - slow_ycc[:, :1], fast_ycc[:, :1] - slow_ycc[:, :1]
    share = (moved / torch.where(span == 0, torch.ones_like(span), span)).clamp(0, 1)
    step = ACCELERATION_SCALE * accel * luminance((fast_in - slow_in).abs()) * share
    step = torch.where(young, torch.zeros_like(step), step)
    to_input = noisy_mean - fast_in
    dist = luminance(to_input.abs())
    # a step of luminance min(step, dist) along to_input: never past this frame's mean
    acceleration = to_input * (torch.minimum(step, dist) / dist.clamp_min(1e-12))
    out_slow, out_fast = out_slow + acceleration, fast_in + acceleration

    # reset where the slow history's luminance leaves this frame's 5x5 mean by more than both sigmas
    lum_slow, lum_mean, lum_noisy = luminance(slow_in), luminance(noisy_mean), luminance(noisy)
    sigma_t = params.antilag_temporal_sigma_scale * torch.sqrt(
        (box_mean(lum_noisy * lum_noisy, 2, hit) - lum_mean * lum_mean).clamp_min(0) + 1e-12)
    sigma_s = params.antilag_spatial_sigma_scale * box_sigma[:, :1]
    amount = (reset * ((lum_slow - lum_mean).abs() - sigma_s - sigma_t).clamp_min(0)
              / (1e-6 + torch.maximum(lum_slow, lum_mean) + sigma_s + sigma_t)).clamp(0, 1)
    out_slow, out_fast = torch.lerp(out_slow, noisy, amount), torch.lerp(out_fast, noisy, amount)

    m = moments(packed)
    followed_in, followed_out = (slow_in, out_slow) if params.moments_at_slow_rate else (fast_in, out_fast)
    m1 = m[:, :1] + luminance(followed_out) - luminance(followed_in)
    # NRD's 2nd-moment correction: the variance m2 - m1^2 survives the change of the mean
    m2 = (m[:, 1:2] + m1 * m1 - m[:, :1] * m[:, :1]).clamp_min(0)

    surface = hit > 0
    return pack(torch.where(surface, out_slow, slow_in), torch.where(surface, out_fast, fast_in),
                torch.where(surface, torch.cat([m1, m2], 1), m), h)
