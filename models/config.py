"""Model configuration: one named option each, with its default (OIDN's training/config.py style)."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from rtdenoise.config import Strict
from rtdenoise.denoise.common.reproject import ReprojectConfig

# G-buffer inputs the network can take (each optional: a diffuse-only model drops the specular ones).
# AffinityConfig fields that change no weight's shape or meaning: a bench or a user may set them on a trained model
# (``rtdenoise bench`` methods.overrides, :func:`rtdenoise.app.methods.run_method`)
RUNTIME_SETTINGS = ("energy_radius", "energy_blend", "emission_surface_motion", "emission_sample_hold",
                    "emission_hold_clamp", "emission_restart", "factor_energy_radius", "max_radiance")
MODEL_INPUTS = ("albedo", "specular_albedo", "normal", "depth", "roughness", "motion", "emission", "jitter")

# Width of each size: (low-res feature width, full-res U-Net widths level 1/2/3). Chosen so that MAC per output
# pixel lands near the targets stated in docs/MODELS.md (tiny <= 30k).
SIZES: dict[str, tuple[int, tuple[int, int, int]]] = {
    "tiny": (16, (12, 24, 32)),
    "small": (24, (24, 40, 56)),
    "base": (32, (32, 64, 96)),
}


class ModelConfig(Strict):

    size: Literal["tiny", "small", "base"] = Field("tiny", description="width preset, see SIZES")
    scale: float = Field(1.0, ge=1.0, le=3.0, description="output / input per axis (1, 1.3, 1.5, 1.7, 2, 3)")
    inputs: list[str] = Field(default_factory=lambda: ["albedo", "normal", "depth", "motion", "jitter"],
                              description=f"G-buffers fed to the network, from {MODEL_INPUTS}")
    output: Literal["kpn", "direct"] = Field("kpn", description="kpn: per-pixel blend of warped history and "
                                             "upsampled input candidates; direct: predict the colour")
    recurrent: bool = Field(True, description="feed the warped previous output back")
    hidden: int = Field(4, ge=0, description="channels of an explicit recurrent state tensor (0: none)")

    def widths(self) -> tuple[int, tuple[int, int, int]]:
        return SIZES[self.size]

    def model_post_init(self, __context) -> None:
        bad = [i for i in self.inputs if i not in MODEL_INPUTS]
        if bad:
            raise ValueError(f"model.inputs: unknown {bad}; choose from {list(MODEL_INPUTS)}")


class AffinityConfig(Strict):
    """The affinity filter network (models/affinity.py): a small U-Net drives the project's reprojection, a
    temporal blend and a-trous levels of feature-affinity taps. One model serves every scale: it denoises at input
    size and the filters' remodulation brings it to the output size, so it has no ``scale``."""


    arch: Literal["affinity"] = Field("affinity", description="selects this model class (the U-Net/KPN has none)")
    width: int = Field(16, ge=4, le=64, description="U-Net channels at input size (2x at half size); MAC/px grows "
                       "with its square (16: ~20k MAC/px with the taps, docs/MODELS.md)")
    levels: int = Field(5, ge=1, le=6, description="a-trous levels (steps 1, 2, 4, ...): filter radius 2^(levels+1)")
    taps: Literal[3, 5] = Field(5, description="taps per axis of a level (5: B3 spline as SVGF, 3: 3x3 gaussian)")
    feature_dims: int = Field(8, ge=5, le=16, description="feature dimensions per a-trous level (the first 4 start "
                              "as the guide: normal, depth)")
    alpha_min: float = Field(0.05, gt=0.0, le=1.0, description="the untrained temporal blend max(1/h, alpha_min) "
                             "(SVGF's schedule; the network scales it per pixel)")
    max_history: int = Field(32, ge=1, le=1024, description="history length cap")
    gradient_input: bool = Field(False, description="read ``reshade`` and compute A-SVGF's temporal gradients and "
                                 "antilag lambda (denoise/asvgf/gradients.py, A-SVGF's defaults): lambda drops the "
                                 "history where the shading changed (A-SVGF's rule) and is a U-Net input; a sequence "
                                 "without ``reshade`` runs with lambda 0")
    feedback: Literal["output", "temporal"] = Field("temporal", description="what the history keeps: the filtered "
                                                    "output (the paper's recursive filter) or the temporal blend "
                                                    "before the a-trous levels (SVGF's feedback_level -1)")
    energy_radius: int = Field(16, ge=0, le=256, description="the a-trous output's illumination is rescaled so "
                               "that its luminance summed over every (2r + 1)^2 window of surface pixels equals the "
                               "temporal blend's (the ratio clamped to [0.8, 1.25]): learnt kernels that keep a "
                               "bright sample out of its neighbours lose its light (keep_light in "
                               "denoise/common/modulation.py); 0: off, the form the committed model was trained with")
    energy_blend: bool = Field(True, description="with energy_radius: the temporal blend too keeps the light of "
                               "the blend at the schedule alpha0 that its learnt per-pixel weight scales (a weight "
                               "that keeps bright samples out of the history darkens it frame after frame, as it is "
                               "fed back); false: only the a-trous output is rescaled")
    # the remodulation (denoise/common/modulation.py): same meaning and defaults as the filters' settings
    supersample_factors: bool = Field(True, description="remodulate with albedo/emission accumulated over frames")
    factors_at_output: bool = Field(True, description="upscaling: accumulate those factors at output size (TAAU)")
    factor_alpha: float = Field(0.1, ge=0.01, le=1.0, description="minimum blend weight of the factors' history")
    factor_box_sigma: float = Field(1.0, ge=0.0, le=15.0, description="the factors' history clamp box, in std")
    factor_history_bicubic: bool = Field(True, description="the factors' history is read bicubically at its "
                                         "reprojected position (the filters' setting, denoise/common/params.py; false: "
                                         "bilinearly, the form the committed model was trained with: held-out test "
                                         "1x 0.23 dB lower, val 1x 0.33)")
    emission_minmax_box: bool = Field(True, description="the emission's history is clamped to the 3x3 min/max of "
                                      "this frame's emission (false: the albedo's mean +- sigma box)")
    emission_surface_motion: float = Field(2.0, ge=0.0, le=1e9, description="pixels moving this far (input px) or "
                                           "more read their emission history per surface (the filters' setting, "
                                           "denoise/common/params.py; 1e9: never, every pixel read bilinearly)")
    emission_sample_hold: bool = Field(True, description="upscaling: each output pixel holds the emission of the "
                                       "last sample inside it (read with the nearest emitter's motion, clamped to "
                                       "this frame's 3x3 min/max); false: blended as the albedo")
    emission_hold_clamp: bool = Field(True, description="with emission_sample_hold: a held pixel without a sample "
                                      "inside it this frame is clamped to the 3x3 min/max (the filters' setting, "
                                      "denoise/common/params.py)")
    factor_energy_radius: int = Field(32, ge=0, le=256, description="upscaling: the illumination times the "
                                      "accumulated factors keeps the light of the illumination times this frame's "
                                      "factors over every (2r + 1)^2 window (the filters' setting, "
                                      "denoise/common/params.py; 0: off)")
    emission_restart: bool = Field(True, description="upscaling: where the emission's 3x3 sum changed against its "
                                   "history, the history is replaced by this frame's by that much (the filters' "
                                   "setting, denoise/common/params.py; false: the form the committed model was "
                                   "trained with)")
    albedo_eps: float = Field(1e-3, gt=0.0, description="demodulation floor max(albedo, eps)")
    max_radiance: float = Field(65504.0, gt=1.0, description="input radiance ceiling (fireflies, +Inf)")

    # the per-surface emission read (denoise/common/modulation.py surface_read) tests the taps as the network's
    # reprojection does: ReprojectConfig's defaults, fixed (class constants, not config fields)
    depth_tolerance: ClassVar[float] = ReprojectConfig.depth_tolerance
    normal_tolerance: ClassVar[float] = ReprojectConfig.normal_tolerance
    temperature: ClassVar[float] = ReprojectConfig.temperature
    fallback_3x3: ClassVar[bool] = ReprojectConfig.fallback_3x3


def model_config_of(blob: dict) -> ModelConfig | AffinityConfig:
    """The model config stored in a model file or checkpoint: an ``arch: affinity`` entry is an
    :class:`AffinityConfig`, anything else (today's files have no ``arch``) a :class:`ModelConfig`."""
    return AffinityConfig.model_validate(blob) if blob.get("arch") == "affinity" else ModelConfig.model_validate(blob)
