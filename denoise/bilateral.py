"""Cross-bilateral filter: one joint bilateral blur of the demodulated colour, guided by albedo, normal, depth.

The blur itself is kornia's ``joint_bilateral_blur`` (one colour sigma over a multi-channel guidance, L1 distance):
the guidance is [albedo / sigma_albedo, normal / sigma_normal, log(depth) / sigma_depth] so one unit sigma
weighs the three features with their own scales, and each scale stays a differentiable tensor. Where kornia
does not fit: it has no per-pixel validity, so background pixels are kept as seen (not blurred) by the caller,
and a single frame has no temporal reuse at all (this method is the spatial-only baseline).

The declared sample count (``spp`` of sequence.json, via ``frame.extras``) sets how much of the input is kept: the
Monte Carlo variance of a pixel falls as 1 / spp while the blur's bias does not, so the MSE-optimal blend of the
input x and its blur m keeps the share g = spp / (spp + noise_to_bias) of x (a Wiener gain with one global
variance-to-squared-bias ratio). The blend is done on x / (1 + x), so a 1e6 firefly cannot leak through at any g.
At 1 spp g is 1 % (the plain blur to 0.005 dB); a clean input declared as such (a converged render at its
sample count, or an exact image at a very large one) is left nearly as it is, which no spatial filter could
otherwise tell from noise. noise_to_bias = 100 maximises the mean PSNR over 1, 4, 16 and 64 spp on
configs/data/spp_sweep.yaml (docs/DENOISERS.md, "Declared sample count"). kornia has no such blend: written here.
"""

from __future__ import annotations

from dataclasses import dataclass

import kornia.filters as KF
import torch
from torch import Tensor

from rtdenoise.frame import Frame

from .common.checks import check_frame
from .common.inputs import samples_per_pixel
from .common.modulation import demodulate, remodulate
from .common.params import (FIREFLY_RATIO_SPATIAL, ParamsBase, firefly_keep_window_setting, firefly_ratio_knob,
                            knob, setting)

NAME = "bilateral"
CHANNELS = ("color", "albedo", "specular_albedo", "normal", "depth")


@dataclass
class Params(ParamsBase):
    METHOD = "bilateral"

    sigma_space: Tensor = knob(3.0, 0.3, 30.0, "spatial gaussian sigma, pixels", "this project")
    sigma_albedo: Tensor = knob(0.1, 1e-3, 10.0, "albedo difference at which the weight falls to 1/e",
                                "this project")
    sigma_normal: Tensor = knob(0.2, 1e-3, 10.0, "normal difference (L1 over xyz) scale", "this project")
    sigma_depth: Tensor = knob(0.05, 1e-4, 10.0, "relative depth difference scale", "this project")
    noise_to_bias: Tensor = knob(100.0, 1e-2, 1e6, "1-spp noise variance over the blur's squared bias: the output "
                                 "keeps spp / (spp + noise_to_bias) of the input (1 % at 1 spp)",
                                 "this project: fitted on configs/data/spp_sweep.yaml")
    firefly_ratio: Tensor = firefly_ratio_knob(FIREFLY_RATIO_SPATIAL)
    firefly_keep_window: float = firefly_keep_window_setting()
    kernel_size: int = setting(9, "taps per axis (odd)", "this project", (3, 31))
    specular_in_albedo: bool = setting(True, "demodulate by albedo + specular_albedo (metals: albedo 0)",
                                       "this project")
    albedo_eps: float = setting(1e-3, "demodulation floor", "Falcor 1e-3", (1e-8, 1.0))
    max_radiance: float = setting(65504.0, "input radiance ceiling", "this project: fp16 max", (1.0, 1e30))


@dataclass
class State:
    """The bilateral filter is spatial only: nothing is carried between frames."""


def channels(contents, present) -> list[str]:
    names = list(CHANNELS) + (["emission"] if contents is None or contents.emission else [])
    return [n for n in names if n in present]


def step(frame: Frame, state: State | None, params: Params) -> tuple[Tensor, State]:
    """Denoise ``frame`` (needs color, depth, normal; albedo/emission when present) -> ((B, 3, H_out, W_out), State)."""
    check_frame(frame, "bilateral.step", "depth", "normal")
    demod = demodulate(frame, params.max_radiance, params.albedo_eps, specular_in_albedo=params.specular_in_albedo,
                       firefly_ratio=params.firefly_ratio * samples_per_pixel(frame),
                       firefly_keep_window=params.firefly_keep_window)
    g = demod.guide
    # log depth: |log z_p - log z_q| ~ the relative depth difference, scale-free along the view axis
    logz = torch.log(g.depth.clamp_min(1e-6)) * g.hit
    # background is pushed far away in guidance space so no surface pixel averages it in (and vice versa)
    bg = (1 - g.hit) * 1e4
    guidance = torch.cat([demod.factor * g.hit / params.sigma_albedo + bg, g.normal / params.sigma_normal + bg,
                          logz / params.sigma_depth + bg], 1)
    b = demod.color.shape[0]
    k = int(params.kernel_size) | 1
    sig_s = (params.sigma_space * torch.ones(b, 2, dtype=demod.compute_dtype))
    one = torch.ones(b, dtype=demod.compute_dtype)
    blurred = KF.joint_bilateral_blur(demod.illumination, guidance, k, one, sig_s, border_type="reflect")
    spp = samples_per_pixel(frame)
    kept = spp / (spp + params.noise_to_bias.to(demod.compute_dtype))
    out, _ = remodulate([blend_compressed(blurred, demod.illumination, kept)], [demod.factor], demod.emission,
                        demod.color, g.hit, params.albedo_eps, frame, params, None, None)
    return out.to(demod.dtype), State()


def blend_compressed(base: Tensor, x: Tensor, kept: Tensor) -> Tensor:
    """base + kept * (x - base) on c = v / (1 + v) (radiance >= 0), mapped back: a firefly in ``x`` adds at most
    ``kept`` to c, so at a small ``kept`` it cannot leak through as it would in a linear blend."""
    cb, cx = base / (1 + base), x / (1 + x)
    c = (cb + kept * (cx - cb)).clamp(0.0, 1.0 - 1e-6)
    return c / (1 - c)
