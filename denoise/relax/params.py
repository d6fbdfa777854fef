"""ReLAX parameters and state (NVIDIA NRD v4.14 ``RelaxSettings`` defaults unless marked otherwise)."""

from __future__ import annotations

from dataclasses import dataclass

from torch import Tensor

from ..common.params import (ParamsBase, emission_hold_clamp_setting, emission_minmax_box_setting,
                             emission_restart_setting, factor_energy_radius_setting, factor_presence_setting,
                             factor_history_bicubic_setting,
                             emission_sample_hold_setting,
                             emission_surface_motion_setting, factors_at_output_setting, firefly_ratio_knob,
                             firefly_keep_window_setting, firefly_sigma_knob, knob, setting)
from ..common.reproject import PrevGeometry
from ..common.state import carried, nested, validity


@dataclass
class RelaxParams(ParamsBase):
    METHOD = "relax"

    phi_luminance_diffuse: Tensor = knob(2.0, 0.05, 100.0, "a-trous luminance weight scale (units of sqrt(var))",
                                         "NRD diffusePhiLuminance 2")
    phi_luminance_specular: Tensor = knob(1.0, 0.05, 100.0, "same for specular", "NRD specularPhiLuminance 1")
    lobe_angle_fraction: Tensor = knob(0.5, 0.01, 0.99, "fraction p of the GGX lobe allowed to mix: normal weight "
                                       "half-angle atan(r^2 p / (1 - p))", "NRD lobeAngleFraction 0.5")
    roughness_fraction: Tensor = knob(0.15, 0.01, 1.0, "roughness difference tolerance 1 / lerp(0.01, 1, r f)",
                                      "NRD roughnessFraction 0.15")
    depth_threshold: Tensor = knob(0.003, 1e-4, 0.1, "plane-distance tolerance, fraction of view z",
                                   "NRD depthThreshold 0.003")
    clamp_sigma_scale: Tensor = knob(2.0, 0.5, 10.0, "history clamp box = mean +- scale * sigma of the fast history",
                                     "NRD historyClampingColorBoxSigmaScale 2")
    antilag_acceleration: Tensor = knob(0.3, 0.0, 1.0, "history acceleration where the clamp moved the slow "
                                        "history: both histories step toward the 5x5 mean of this frame's input by "
                                        "10 x this x the clamp's share x |fast - slow| (specular a third of it); "
                                        "0: off", "NRD RelaxAntilagSettings::accelerationAmount 0.3 (x "
                                        "RELAX_ANTILAG_ACCELERATION_AMOUNT_SCALE 10, RELAX_HistoryClamping)")
    antilag_reset: Tensor = knob(0.5, 0.0, 1.0, "partial history reset toward this frame's input where the slow "
                                 "history's luminance leaves the 5x5 input mean by more than the two sigmas below "
                                 "(specular half of it); 0: off", "NRD RelaxAntilagSettings::resetAmount 0.5")
    antilag_spatial_sigma_scale: Tensor = knob(4.5, 0.0, 20.0, "reset tolerance, units of the fast history's 5x5 "
                                               "luma sigma", "NRD RelaxAntilagSettings::spatialSigmaScale 4.5")
    antilag_temporal_sigma_scale: Tensor = knob(0.5, 0.0, 20.0, "reset tolerance, units of this frame's 5x5 input "
                                                "luminance sigma", "NRD RelaxAntilagSettings::temporalSigmaScale 0.5")
    factor_alpha: Tensor = knob(0.1, 0.01, 1.0, "minimum blend weight of this frame's demodulation factors and "
                                "emission into their supersampled history", "this project: Falcor TAA alpha 0.1 "
                                "(denoise/common/modulation.py)")
    factor_box_sigma: Tensor = knob(1.0, 0.0, 15.0, "that history is clamped to mean +- this x std of the current 3x3 "
                                    "YCoCg factors", "this project: Falcor TAA colour box 1.0")
    min_hit_distance_weight: float = setting(0.1, "floor of the hit-distance factor of the pre-pass radius (sets "
                                             "tap positions: not differentiable)", "NRD minHitDistanceWeight 0.1",
                                             (0.0, 1.0))
    depth_tolerance: Tensor = knob(10.0, 0.5, 100.0, "reprojection depth test (SVGF form, see temporal.py)",
                                   "Falcor 10")
    normal_tolerance: Tensor = knob(16.0, 0.5, 100.0, "reprojection normal test (SVGF form)", "Falcor 16")
    firefly_ratio: Tensor = firefly_ratio_knob()
    firefly_sigma: Tensor = firefly_sigma_knob()
    firefly_keep_window: float = firefly_keep_window_setting()
    max_accumulated_frames_diffuse: int = setting(30, "slow history cap", "NRD 30", (1, 255))
    max_accumulated_frames_specular: int = setting(30, "slow history cap", "NRD 30", (1, 255))
    fast_history_frames: int = setting(6, "fast history cap (the clamp box source)", "NRD 6", (1, 255))
    moments_at_slow_rate: bool = setting(True, "the luminance moments accumulate at the slow history's rate and "
                                         "follow its clamp, acceleration and reset (the variance m2 - m1^2 is kept "
                                         "through them); false: at the fast rate, following the fast history",
                                         "NRD (2nd moment in the slow history's alpha, RELAX_TemporalAccumulation; "
                                         "2nd-moment correction, RELAX_HistoryClamping)")
    history_fix_frames: int = setting(3, "history fix applies while h <= this", "NRD historyFixFrameNum 3", (0, 16))
    history_fix_stride: float = setting(14.0, "history fix tap stride = round(stride / (1 + h)) px (0 px: no fix)",
                                        "NRD 14", (1.0, 64.0))
    prepass_radius_diffuse: float = setting(0.0, "pre-pass blur radius, px (scaled by hit distance / frustum); 0: off",
                                            "this project 0 (NRD diffusePrepassBlurRadius 30; docs/DENOISERS.md "
                                            "'ReLAX defaults')", (0.0, 100.0))
    prepass_radius_specular: float = setting(0.0, "pre-pass blur radius, px; 0: off", "this project 0 (NRD "
                                             "specularPrepassBlurRadius 50)", (0.0, 100.0))
    atrous_iterations: int = setting(5, "a-trous levels (3x3 taps at step 2^i)", "NRD atrousIterationNum 5", (0, 8))
    lobe_fraction_per_step: bool = setting(True, "the diffuse normal weight of a-trous level i uses lobe fraction "
                                           "lobe_angle_fraction / sqrt(2^i): stricter at the wider steps; false: "
                                           "the same fraction at every level", "NRD RELAX_Atrous "
                                           "(gLobeAngleFraction / sqrt(gStepSize))")
    symmetric_luminance_weight: bool = setting(True, "luminance weight uses the mean variance of centre and tap "
                                               "(energy-preserving)", "this project (NRD: centre only, set false)")
    young_spatial_frames: int = setting(1, "pixels with h <= this first take the 5x5 mean of their neighbours "
                                        "(diffuse-lobe normal weight and plane distance, specular too; 0: off)",
                                        "this project 1 (NRD AtrousSmem: h < 4, no depth weight; docs/DENOISERS.md "
                                        "'ReLAX defaults')", (0, 16))
    anti_firefly: bool = setting(False, "replace a centre above its 3x3 neighbourhood max by that max",
                                 "NRD enableAntiFirefly false")
    virtual_motion: bool = setting(True, "specular: blend surface and virtual motion by the GGX dominant factor",
                                   "NRD")
    virtual_hitdist_min_3x3: bool = setting(True, "virtual motion uses the smallest hit distance of the 3x3 "
                                            "neighbourhood (misses ignored); false: the pixel's own", "NRD "
                                            "RELAX_TemporalAccumulation (minHitDist3x3)")
    virtual_curvature: bool = setting(True, "virtual motion focuses the hit distance through the reflector's "
                                      "curvature along the motion (thin lens: hit / (2 C hit + 1)); false: a flat "
                                      "reflector", "NRD ApplyThinLensEquation, RELAX_TemporalAccumulation")
    lobe_angle_slack_deg: float = setting(0.15, "extra degrees added to the lobe half-angle (mirrors keep 1 px)",
                                          "NRD specularLobeAngleSlack 0.15", (0.0, 90.0))
    nrd_factors: bool = setting(True, "demodulate by NRD's per-lobe factors (diffuse lerp(0.02, 1, (1 - F) albedo), "
                                "specular lerp(0.02, 1, F lerp(0.1, 1, r))); false: both signals by albedo + "
                                "specular_albedo, SVGF's factor (keeps the real scenes' energy, blurs texture on the "
                                "project's renders: docs/DENOISERS.md 'ReLAX demodulation')", "NRD")
    supersample_factors: bool = setting(True, "remodulate with the factors and emission accumulated over frames "
                                        "(their pixel-area average under jitter) instead of this frame's sample",
                                        "this project (NRD: this frame's, set false)")
    factors_at_output: bool = factors_at_output_setting()
    emission_minmax_box: bool = emission_minmax_box_setting()
    factor_history_bicubic: bool = factor_history_bicubic_setting()
    emission_surface_motion: float = emission_surface_motion_setting()
    emission_sample_hold: bool = emission_sample_hold_setting()
    emission_hold_clamp: bool = emission_hold_clamp_setting()
    emission_restart: bool = emission_restart_setting()
    factor_energy_radius: int = factor_energy_radius_setting()
    factor_presence: bool = factor_presence_setting()
    temperature: float = setting(0.0, "0: hard reprojection tests; > 0: soft (tuning)", "this project", (0.0, 100.0))
    fallback_3x3: bool = setting(True, "3x3 search when no bilinear tap is valid", "Falcor")
    history_at_sample: bool = setting(False, "read the history where the geometry is read, at this pixel's jittered "
                                      "sample (centre + jitter_t + motion - jitter_t-1); false: at the pixel centre "
                                      "+ motion, so a static view is never resampled", "Falcor/NRD/Q2RTX: the centre "
                                      "(docs/DENOISERS.md 'One history convention')")
    radius_reference_height: int = setting(1080, "NRD's pixel radii (pre-pass radii, history-fix stride) are meant for "
                                           "this image height and scale by H / it (0: unscaled); at 96x96 the "
                                           "unscaled radii blur a third of the image", "this project (NRD: "
                                           "unscaled, set 0; docs/DENOISERS.md 'ReLAX defaults')", (0, 8640))
    history_confidence: bool = setting(True, "where the frame carries gradient_samples (format v1), both histories "
                                       "are capped at max accumulated frames x (1 - lambda), lambda A-SVGF's "
                                       "temporal-gradient chain (NRD's IN_DIFF/SPEC_CONFIDENCE inputs)",
                                       "NRD RELAX_TemporalAccumulation (gHasHistoryConfidence); the confidence "
                                       "from Schied et al. 2018 / Q2RTX gradients (denoise/asvgf/gradients.py)")
    gradient_tolerance: float = setting(0.0, "history_confidence: abs(delta) below this (luminance units) is noise, "
                                        "not change (a setting here: the conformance renders have no gradient "
                                        "samples to tune it on)", "A-SVGF's (0 = the paper)", (0.0, 10.0))
    gradient_iterations: int = setting(3, "history_confidence: a-trous iterations on the 1/3-res gradients",
                                       "A-SVGF's", (0, 6))
    lambda_max_3x3: bool = setting(True, "history_confidence: dilate lambda by its 3x3 low-res max", "Q2RTX")
    gradient_sigma_n: float = setting(128.0, "history_confidence: the gradient a-trous' normal exponent",
                                      "A-SVGF's sigma_n default", (1.0, 512.0))
    variance_of_mean: bool = setting(True, "the a-trous luminance weight uses the variance of the accumulated "
                                     "mean (moment variance / h) instead of a single sample's",
                                     "this project (NRD: per-sample, set false; docs/DENOISERS.md 'ReLAX defaults')")
    max_radiance: float = setting(65504.0, "input radiance ceiling", "this project: fp16 max (NRD expects [0, 250])",
                                  (1.0, 1e30))


@dataclass
class RelaxState:
    """Per signal: (slow history 3, fast history 3, moments 2, history length 1) packed (B, 9, H, W)."""

    diffuse: Tensor = carried(("B", 9, "H", "W"), "diffuse history, packed (relax/pack.py): slow colour 0:3 and "
                              "fast colour 3:6 (demodulated by NRD's diffuse factor, linear), luminance moments "
                              "(L, L^2) 6:8, stored as (L, sqrt L^2) (denoise/common/precision.py; at the slow or the fast rate: "
                              "moments_at_slow_rate), history length "
                              "8:9; the clamped temporal result (after history fix, clamp and antilag, before "
                              "anti-firefly and the a-trous)")
    specular: Tensor | None = carried(("B", 9, "H", "W"), "the same for the specular signal (None when the scene "
                                      "has none)")
    prev: PrevGeometry = nested(PrevGeometry)
    factors: Tensor | None = carried(
        ("B", 10, "H", "W"), "supersampled remodulation factors (denoise/common/modulation.py): NRD diffuse factor "
        "0:3, specular factor 3:6, emission 6:9 (each when the scene has it), frame count 9:10. At output size "
        "(factors_at_output, upscaling): the factors 0:6 (0 on background), emission 6:9 (the colour seen on "
        "background), summed sample weight 9:10", only_if="supersample_factors", at_output="factors_at_output",
        default=None)
    valid: Tensor | None = validity()


def pixel_radius(value: float, params, height: int) -> float:
    """An NRD pixel radius at this image height (``radius_reference_height``; 0 keeps it as given)."""
    ref = int(params.radius_reference_height)
    return float(value) if ref <= 0 else float(value) * height / ref
