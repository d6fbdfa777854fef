"""A-SVGF parameters and state (Schied et al. 2018; Q2RTX asvgf_*.comp where it ships a value)."""

from __future__ import annotations

from dataclasses import dataclass

from torch import Tensor

from ..common.params import knob, setting
from ..common.state import carried, diagnostic
from ..svgf.params import SVGFParams, SVGFState


@dataclass
class ASVGFParams(SVGFParams):
    METHOD = "asvgf"

    gradient_tolerance: Tensor = knob(0.0, 0.0, 10.0, "|delta| below this (luminance units) is noise, not change",
                                      "0 = the paper (Schied et al. 2018, eq. 10)")
    history_shrink_power: Tensor = knob(10.0, 0.0, 50.0, "history length after a change: h (1 - lambda)^power",
                                        "Q2RTX 10")
    gradient_iterations: int = setting(3, "a-trous iterations on the 1/3-res gradients (3x3 taps, step 2^i)",
                                       "paper: a few; this project 3", (0, 6))
    forward_gradients: bool = setting(
        True, "temporal gradients from the forward-projected samples (channel gradient_samples: shading change of "
        "the same surface point, on this frame's grid) where a sequence has them; false, or a sequence without "
        "them: from reshade (the previous frame's rays re-shaded: motion counts as change)",
        "Schied et al. 2018 sec. 4, Q2RTX asvgf_fwd_project (reshade: this project's earlier form)")
    lambda_max_3x3: bool = setting(True, "dilate lambda by its 3x3 low-res max (catches stratum edges)", "Q2RTX")
    antilag_factors: bool = setting(True, "lambda also restarts the supersampled factors' history within 1 px of an "
                                    "emitting sample (their confidence x (1 - lambda)), so a lamp "
                                    "that comes on or changes brightness is seen at once; false: they blend at factor_alpha "
                                    "through the change (val light switch: the lamp that came on at 0.70 of its light, "
                                    "0.87 four frames later)",
                                    "this project (docs/DENOISERS.md 'A lamp that changes brightness')")
    levels: int = setting(5, "maximum a-trous levels (the per-pixel count is 1..levels)", "paper 5", (0, 8))
    adaptive_levels: bool = setting(True, "per-pixel level count from the estimated noise (skipped work skipped)",
                                    "this project's design (not in the reference code)")
    min_levels: int = setting(1, "fewest a-trous levels any pixel gets", "this project", (0, 8))
    target_noise: float = setting(0.1, "a pixel stops when its relative std sqrt(var)/L, halved per level, would "
                                  "fall below this: n = ceil(log2(std / (L target)))", "this project", (1e-4, 10.0))
    sparse_below: float = setting(0.12, "a level runs compacted (only its active pixels) when they are fewer than "
                                  "this fraction of the hit pixels, else densely with a mask (1: always compacted)",
                                  "this project (break-even measured in docs/DENOISERS.md)", (0.0, 1.0))


@dataclass
class ASVGFState(SVGFState):
    luminance: Tensor | None = carried(("B", 1, "H", "W"), "luminance of last frame's sanitised noisy colour (the "
                                       "gradient baseline)", default=None)
    antilag: Tensor | None = diagnostic("(B, 1, H, W) lambda used this frame")
    level_count: Tensor | None = diagnostic("(B, 1, H, W) a-trous levels each pixel got this frame")
    stats: dict | None = diagnostic("the a-trous work this frame (adaptive_atrous: pixel_levels, "
                                    "computed_pixel_levels, full_pixel_levels, sparse_levels)")
