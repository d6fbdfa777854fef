"""SVGF parameters and state (Schied et al. 2017; shipped defaults from Falcor's SVGFPass)."""

from __future__ import annotations

from dataclasses import dataclass

from torch import Tensor

from ..common.params import (ParamsBase, emission_hold_clamp_setting, emission_minmax_box_setting,
                             emission_restart_setting, factor_energy_radius_setting,
                             factor_history_bicubic_setting,
                             emission_sample_hold_setting,
                             emission_surface_motion_setting, factors_at_output_setting, firefly_ratio_knob,
                             firefly_keep_window_setting, firefly_sigma_knob, knob, setting)
from ..common.reproject import PrevGeometry
from ..common.state import carried, nested, validity


@dataclass
class SVGFParams(ParamsBase):
    METHOD = "svgf"

    alpha_color: Tensor = knob(0.05, 0.005, 1.0, "minimum blend weight of the new frame into colour history "
                               "(lower: less noise, more lag)", "paper and Falcor 0.05")
    alpha_moments: Tensor = knob(0.2, 0.005, 1.0, "minimum blend weight of the new frame into the luminance moments",
                                 "paper and Falcor 0.2")
    sigma_l: Tensor = knob(4.0, 0.1, 200.0, "luminance edge-stopping scale, in units of sqrt(variance) "
                           "(higher: blurs more)", "paper 4 (Falcor 10; docs/DENOISERS.md 'SVGF defaults')")
    sigma_z: Tensor = knob(1.0, 0.01, 100.0, "depth edge-stopping scale, in units of fwidth(z) |p - q|", "paper/Falcor 1")
    sigma_n: Tensor = knob(128.0, 1.0, 512.0, "normal edge-stopping exponent on n_p . n_q (higher: sharper)",
                           "paper/Falcor 128")
    depth_tolerance: Tensor = knob(10.0, 0.5, 100.0, "reprojection depth test |dz| / (fwidth z + 0.01) < tol",
                                   "Falcor 10")
    normal_tolerance: Tensor = knob(16.0, 0.5, 100.0, "reprojection normal test |dn| / (fwidth n + 0.01) < tol",
                                    "Falcor 16")
    factor_alpha: Tensor = knob(0.1, 0.01, 1.0, "minimum blend weight of this frame's albedo/emission into their "
                                "supersampled history (lower: smoother edges, more lag)",
                                "this project: Falcor TAA alpha 0.1 (denoise/common/modulation.py)")
    factor_box_sigma: Tensor = knob(1.0, 0.0, 15.0, "that history is clamped to mean +- this x std of the current 3x3 "
                                    "YCoCg factors (lower: less ghosting, more aliasing)",
                                    "this project: Falcor TAA colour box 1.0")
    firefly_ratio: Tensor = firefly_ratio_knob()
    firefly_sigma: Tensor = firefly_sigma_knob()
    firefly_keep_window: float = firefly_keep_window_setting()
    symmetric_luminance_weight: bool = setting(True, "luminance weight uses the mean variance of centre and tap "
                                               "(energy-preserving) instead of the centre's",
                                               "this project (paper/Falcor: centre only, set false)")
    levels: int = setting(4, "a-trous iterations (filter radius 2^(levels+1) px)", "Falcor 4 (paper 5)", (0, 8))
    feedback_level: int = setting(-1, "a-trous iteration whose output becomes the colour history "
                                  "(-1: the unfiltered temporal result)",
                                  "this project -1: a filtered history is blurred again every frame (Falcor 1, "
                                  "paper 0; docs/DENOISERS.md 'SVGF defaults')", (-1, 7))
    variance_of_mean: bool = setting(True, "scale the variance that drives the luminance weight to the variance of "
                                     "the integrated colour: x max(1/h, alpha/(2-alpha)) (tightens as history "
                                     "grows)", "this project (paper/Falcor: per-sample variance, set false; "
                                     "docs/DENOISERS.md 'SVGF defaults')")
    supersample_factors: bool = setting(True, "remodulate with the albedo/emission accumulated over frames (their "
                                        "pixel-area average under jitter) instead of this frame's sample",
                                        "this project (paper/Falcor: this frame's, set false; "
                                        "denoise/common/modulation.py)")
    factors_at_output: bool = factors_at_output_setting()
    emission_minmax_box: bool = emission_minmax_box_setting()
    factor_history_bicubic: bool = factor_history_bicubic_setting()
    emission_surface_motion: float = emission_surface_motion_setting()
    emission_sample_hold: bool = emission_sample_hold_setting()
    emission_hold_clamp: bool = emission_hold_clamp_setting()
    emission_restart: bool = emission_restart_setting()
    factor_energy_radius: int = factor_energy_radius_setting()
    max_history: int = setting(32, "history length cap (alpha never below 1 / max_history)", "Falcor 32", (1, 1024))
    variance_history: int = setting(4, "below this history length the variance is estimated spatially (7x7)",
                                    "paper/Falcor 4", (0, 64))
    spatial_filters_color: bool = setting(False, "the h < 4 spatial estimate also replaces the colour by its 7x7 "
                                          "bilateral mean (blurs noise-free input)", "paper: no (default); Falcor: yes")
    spatial_variance_radius: int = setting(3, "radius of that spatial estimate (3: 7x7)", "paper/Falcor 3", (1, 8))
    temperature: float = setting(0.0, "0: hard reprojection tests; > 0: sigmoid width of their soft form (tuning)",
                                 "this project", (0.0, 100.0))
    use_object_id: bool = setting(False, "also reject history from another object id", "paper (Falcor: no)")
    fallback_3x3: bool = setting(True, "3x3 search when no bilinear tap is valid", "Falcor")
    history_at_sample: bool = setting(False, "read the history where the geometry is read, at this pixel's jittered "
                                      "sample (centre + jitter_t + motion - jitter_t-1); false: at the pixel centre "
                                      "+ motion, so a static view is never resampled", "Falcor/NRD/Q2RTX: the centre "
                                      "(docs/DENOISERS.md 'One history convention')")
    specular_in_albedo: bool = setting(True, "demodulate by albedo + specular_albedo (metals: albedo 0)",
                                       "this project (Falcor/paper: albedo only, set false)")
    albedo_eps: float = setting(1e-3, "demodulation floor max(albedo, eps)", "Falcor 1e-3", (1e-8, 1.0))
    max_radiance: float = setting(65504.0, "input radiance ceiling (+Inf and fireflies clamp here)",
                                  "this project: fp16 max", (1.0, 1e30))


@dataclass
class SVGFState:
    """What SVGF carries from frame to frame (at input size, the upscaled factors at output size; storage dtype)."""

    illumination: Tensor = carried(("B", 3, "H", "W"), "demodulated colour history: the feedback a-trous level's "
                                   "output (linear, / albedo; feedback_level -1: the temporal result)")
    moments: Tensor = carried(("B", 2, "H", "W"), "temporally integrated (L, L^2) of the new samples' luminance, "
                              "stored as (L, sqrt L^2) (denoise/common/precision.py)")
    history: Tensor = carried(("B", 1, "H", "W"), "history length h in frames (1 after a reset, capped at "
                              "max_history)")
    prev: PrevGeometry = nested(PrevGeometry)
    factors: Tensor | None = carried(
        ("B", 7, "H", "W"), "supersampled remodulation factors (denoise/common/modulation.py): albedo factor 0:3, "
        "emission 3:6 (when the scene has it; 4 channels without), frame count 6:7. Accumulated at output size "
        "(factors_at_output, upscaling): albedo factor 0:3 (0 on background), emission 3:6 (the colour seen on "
        "background), summed sample weight 6:7", only_if="supersample_factors", at_output="factors_at_output",
        default=None)
    valid: Tensor | None = validity()
