"""Training loss of the neural denoiser: L1 + temporal + perceptual, each weighted by one :class:`LossConfig`.

All terms take linear HDR frames (B, 3, H, W), as the network outputs and the references store them, and return a
scalar mean over the batch. "Display values" below are :func:`rtdenoise.metrics.tonemap` (x / (1 + x) per
channel, then the sRGB encoding), the same mapping the PSNR / SSIM / temporal metrics use.

- ``l1``: mean |f(out) - f(ref)| with f = display values (``l1_space="tonemap"``) or log(1 + x) (``"log"``).
  Both compress highlights so a few fireflies do not dominate the gradient.
- ``temporal``, form ``"dssim"``: DSSIM(out_t, out_{t-1}) on display values -- the issue's design form. It
  penalises any change between consecutive outputs, motion and lighting changes included.
- ``temporal``, form ``"motion_compensated"``: D(out_t - W(out_{t-1}), ref_t - W(ref_{t-1})) on display values,
  D = L1 or DSSIM: only the change the reference does not have is penalised (flicker, lag, ghosting), the same
  quantity as the temporal-error metric but through the caller's warp W. The warp lives with the model; this
  module receives ``out_prev_warped`` / ``ref_prev_warped`` already warped, and an optional validity mask
  (B, 1, H, W) in [0, 1] that removes disoccluded pixels from the mean.
- ``perceptual``: LDR-FLIP (:mod:`.flip_loss`, default), VGG-16 features from a local weights file
  (:mod:`.vgg_loss`) or random-weight features (:mod:`.perceptual`), on display values.

DSSIM is kornia's: (1 - SSIM) / 2 with an 11x11 Gaussian window (sigma 1.5), data range 1, computed with
``eps=0`` so that identical images give exactly 0 (SSIM's c1, c2 already keep the ratio finite).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import kornia
import torch
import torch.nn.functional as F
from pydantic import Field, field_validator, model_validator
from torch import Tensor, nn

from rtdenoise.config import Strict
from rtdenoise.metrics import sanitize, tonemap

from .flip_loss import DEFAULT_PPD, FLIPLoss
from .perceptual import RandomFeaturesLoss
from .vgg_loss import DEFAULT_LAYERS, LAYER_INDEX, VGGLoss

class LossConfig(Strict):
    """Every option of the training loss: one name each, with its default (the ``loss:`` section of a train config).

    A weight of 0 switches its term off (it is then not computed and reported as 0).
    """


    l1_weight: float = Field(1.0, ge=0, description="weight of the L1 term")
    l1_space: Literal["tonemap", "log"] = Field(
        "tonemap", description="L1 on display values (tonemap) or on log(1 + x) of linear HDR (log)")
    temporal_weight: float = Field(0.25, ge=0, description="weight of the temporal term")
    temporal_form: Literal["dssim", "motion_compensated"] = Field(
        "motion_compensated",
        description="dssim: DSSIM(out_t, out_prev_warped) (the design form, penalises all change); "
        "motion_compensated: D(out_t - out_prev_warped, ref_t - ref_prev_warped) (penalises only change the "
        "reference lacks; the default because the design form charges a perfect output for true motion, see "
        "docs/LOSSES.md)")
    temporal_distance: Literal["l1", "dssim"] = Field(
        "l1", description="D of the motion-compensated form; unused by the dssim form")
    ssim_window: int = Field(11, ge=3, le=31, description="DSSIM Gaussian window, taps per axis (odd)")
    energy_weight: float = Field(0.0, ge=0, description="weight of the energy term: L1 of log(1 + x) between the "
                                 "block means of linear HDR output and reference (L1 on display values alone "
                                 "learns a median, darker than the mean under heavy-tailed noise)")
    energy_block: int = Field(8, ge=1, le=64, description="block size (output px) of the energy term's means")
    perceptual_weight: float = Field(0.2, ge=0, description="weight of the perceptual term")
    perceptual_kind: Literal["flip", "vgg", "random_features"] = Field(
        "flip", description="flip: differentiable LDR-FLIP; vgg: VGG-16 features (needs vgg_weights); "
        "random_features: frozen random conv features")
    flip_ppd: float = Field(DEFAULT_PPD, gt=0, description="FLIP observer's pixels per degree (flip_evaluator default)")
    vgg_weights: Path | None = Field(
        None, description="local torch state-dict file of VGG-16 in torchvision naming (features.N.weight)")
    vgg_layers: tuple[str, ...] = Field(DEFAULT_LAYERS, min_length=1, description="VGG-16 ReLU outputs compared")
    random_features_seed: int = Field(0, description="seed of the random-feature network's weights")

    @field_validator("ssim_window")
    @classmethod
    def _odd(cls, v: int) -> int:
        if v % 2 == 0:
            raise ValueError(f"ssim_window must be odd, got {v}")
        return v

    @field_validator("vgg_layers")
    @classmethod
    def _known_layers(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        unknown = [n for n in v if n not in LAYER_INDEX]
        if unknown:
            raise ValueError(f"unknown VGG-16 layer(s) {unknown}; known: {sorted(LAYER_INDEX)}")
        return v

    @model_validator(mode="after")
    def _vgg_needs_weights(self) -> "LossConfig":
        if self.perceptual_kind == "vgg" and self.perceptual_weight > 0 and self.vgg_weights is None:
            raise ValueError("perceptual_kind 'vgg' needs vgg_weights: a local VGG-16 state-dict file "
                             "(no weights can be downloaded here)")
        return self


def _check_pair(a: Tensor, b: Tensor, names: str) -> None:
    if a.dim() != 4 or a.shape[1] != 3 or a.shape != b.shape:
        raise ValueError(f"{names} must be (B, 3, H, W) of one shape, got {tuple(a.shape)} and {tuple(b.shape)}")


def _masked_mean(x: Tensor, valid: Tensor | None) -> Tensor:
    """Mean of (B, C, H, W) over the pixels where valid (B, 1, H, W) in [0, 1] weighs them; 0 if none is valid."""
    if valid is None:
        return x.mean()
    if valid.dim() != 4 or valid.shape[1] != 1 or valid.shape[0] != x.shape[0] or valid.shape[2:] != x.shape[2:]:
        raise ValueError(f"valid must be (B, 1, H, W) matching {tuple(x.shape)}, got {tuple(valid.shape)}")
    w = valid.to(x.dtype).clamp(0, 1)
    return (x * w).sum() / (w.sum() * x.shape[1]).clamp_min(1e-8)


def loss_space(x: Tensor, space: str = "tonemap") -> Tensor:
    """Linear HDR (B, 3, H, W) -> the values a loss compares: display values ("tonemap") or log(1 + x) ("log")."""
    if space == "tonemap":
        return tonemap(x)
    if space == "log":
        return torch.log1p(sanitize(x).clamp_min(0))
    raise ValueError(f"space must be 'tonemap' or 'log', got {space!r}")


def energy_loss(out: Tensor, ref: Tensor, block: int = 8) -> Tensor:
    """Mean |log(1 + m(out)) - log(1 + m(ref))| with m the ``block`` x ``block`` means of linear HDR (B, 3, H, W)
    frames (a partial block at the border is its own mean): where light is lost or added, not where noise is; log
    so a bright emitter's deficit counts by its ratio, not its size. A scalar >= 0."""
    k = min(block, out.shape[-2], out.shape[-1])
    pool = lambda x: F.avg_pool2d(sanitize(x).clamp_min(0), k, k, ceil_mode=True)  # noqa: E731
    return (torch.log1p(pool(out)) - torch.log1p(pool(ref))).abs().mean()


def l1_loss(out: Tensor, ref: Tensor, space: str = "tonemap") -> Tensor:
    """Mean |f(out) - f(ref)| over (B, 3, H, W) linear HDR frames, f from :func:`loss_space`; a scalar >= 0.

    Example:
        >>> x = torch.rand(2, 3, 8, 8)
        >>> float(l1_loss(x, x))
        0.0
    """
    _check_pair(out, ref, "out and ref")
    return (loss_space(out, space) - loss_space(ref, space)).abs().mean()


def dssim_map(a: Tensor, b: Tensor, window: int = 11) -> Tensor:
    """Per-pixel DSSIM (1 - SSIM) / 2 in [0, 1] of (B, C, H, W) images with data range 1 (kornia), same shape.

    The window shrinks to the largest odd size that fits images smaller than it (as :func:`rtdenoise.metrics.ssim`).
    """
    w = min(window, a.shape[-1], a.shape[-2])
    w = max(w if w % 2 == 1 else w - 1, 1)
    # eps=0: identical inputs give SSIM exactly 1 (kornia's default eps biases flat dark images away from 1)
    return ((1.0 - kornia.metrics.ssim(a, b, w, max_val=1.0, eps=0.0)) / 2).clamp(0, 1)


def temporal_dssim_loss(out: Tensor, out_prev_warped: Tensor, valid: Tensor | None = None, window: int = 11) -> Tensor:
    """Design form of the temporal term: DSSIM(out_t, out_{t-1}) on display values; a scalar in [0, 1].

    Args:
        out: output at t, (B, 3, H, W) linear HDR.
        out_prev_warped: output at t-1, (B, 3, H, W), warped to t by the caller (pass it unwarped for the
            design's literal form).
        valid: optional (B, 1, H, W) weights in [0, 1], 0 where the history is invalid (disocclusion).
        window: SSIM window, odd.
    """
    _check_pair(out, out_prev_warped, "out and out_prev_warped")
    return _masked_mean(dssim_map(tonemap(out), tonemap(out_prev_warped), window), valid)


def temporal_mc_loss(
    out: Tensor,
    ref: Tensor,
    out_prev_warped: Tensor,
    ref_prev_warped: Tensor,
    valid: Tensor | None = None,
    distance: str = "l1",
    window: int = 11,
) -> Tensor:
    """Motion-compensated temporal term: D(out_t - W out_{t-1}, ref_t - W ref_{t-1}) on display values.

    Zero whenever the output changes between frames exactly as the reference does, whatever each frame's own
    error; positive for flicker (change the reference does not have) and for lag (change it misses).

    Args:
        out, ref: output and reference at t, (B, 3, H, W) linear HDR.
        out_prev_warped, ref_prev_warped: both at t-1, warped to t with the same warp by the caller.
        valid: optional (B, 1, H, W) weights in [0, 1], 0 where the history is invalid.
        distance: "l1" (mean absolute difference of the two changes) or "dssim" (DSSIM of the changes mapped
            from [-1, 1] to [0, 1] by (d + 1) / 2, so SSIM's data range stays 1).
        window: SSIM window for "dssim", odd.

    Example:
        >>> out, ref = torch.rand(2, 1, 3, 16, 16)
        >>> float(temporal_mc_loss(out, ref, out, ref))  # a static, wrong but stable output: no temporal error
        0.0
    """
    _check_pair(out, ref, "out and ref")
    _check_pair(out_prev_warped, ref_prev_warped, "out_prev_warped and ref_prev_warped")
    _check_pair(out, out_prev_warped, "out and out_prev_warped")
    d_out = tonemap(out) - tonemap(out_prev_warped)
    d_ref = tonemap(ref) - tonemap(ref_prev_warped)
    if distance == "l1":
        return _masked_mean((d_out - d_ref).abs(), valid)
    if distance == "dssim":
        return _masked_mean(dssim_map((d_out + 1) / 2, (d_ref + 1) / 2, window), valid)
    raise ValueError(f"distance must be 'l1' or 'dssim', got {distance!r}")


def build_perceptual(config: LossConfig) -> nn.Module | None:
    """The perceptual module ``config`` asks for, taking display values (input, target) -> scalar; None if off."""
    if config.perceptual_weight == 0:
        return None
    if config.perceptual_kind == "flip":
        return FLIPLoss(config.flip_ppd)
    if config.perceptual_kind == "vgg":
        return VGGLoss(config.vgg_weights, config.vgg_layers)
    return RandomFeaturesLoss(config.random_features_seed)


class DenoiseLoss(nn.Module):
    """The weighted training loss: forward(out, ref, out_prev_warped, ref_prev_warped, valid) -> (total, terms).

    Args (forward):
        out, ref: (B, 3, H, W) linear HDR output and reference at frame t.
        out_prev_warped, ref_prev_warped: (B, 3, H, W) at t-1 warped to t, or None on a sequence's first frame
            (the temporal term is then 0). The "dssim" form needs only ``out_prev_warped``.
        valid: optional (B, 1, H, W) history validity in [0, 1] for the temporal term.

    Returns:
        ``total`` (scalar with gradient) = sum of weight * term, and ``terms``: the unweighted ``l1``,
        ``temporal``, ``perceptual``, ``energy`` values, detached, for logging (0 for a switched-off term).

    Example:
        >>> loss = DenoiseLoss(LossConfig(perceptual_kind="random_features"))
        >>> x = torch.rand(1, 3, 16, 16)
        >>> total, terms = loss(x, x)
        >>> float(total), sorted(terms)
        (0.0, ['energy', 'l1', 'perceptual', 'temporal'])
    """

    def __init__(self, config: LossConfig | None = None) -> None:
        super().__init__()
        self.config = config if config is not None else LossConfig()
        # built once: VGG reads its weights file here, so a bad path fails before the first step
        self.perceptual = build_perceptual(self.config)

    def forward(
        self,
        out: Tensor,
        ref: Tensor,
        out_prev_warped: Tensor | None = None,
        ref_prev_warped: Tensor | None = None,
        valid: Tensor | None = None,
    ) -> tuple[Tensor, dict[str, Tensor]]:
        c = self.config
        _check_pair(out, ref, "out and ref")
        zero = out.new_zeros(())
        terms = {"l1": zero, "temporal": zero, "perceptual": zero, "energy": zero}
        if c.l1_weight > 0:
            terms["l1"] = l1_loss(out, ref, c.l1_space)
        if c.energy_weight > 0:
            terms["energy"] = energy_loss(out, ref, c.energy_block)
        if c.temporal_weight > 0 and out_prev_warped is not None:
            if c.temporal_form == "dssim":
                terms["temporal"] = temporal_dssim_loss(out, out_prev_warped, valid, c.ssim_window)
            else:
                if ref_prev_warped is None:
                    raise ValueError("temporal_form 'motion_compensated' needs ref_prev_warped with out_prev_warped")
                terms["temporal"] = temporal_mc_loss(
                    out, ref, out_prev_warped, ref_prev_warped, valid, c.temporal_distance, c.ssim_window)
        if self.perceptual is not None:
            terms["perceptual"] = self.perceptual(tonemap(out), tonemap(ref))
        total = (c.l1_weight * terms["l1"] + c.temporal_weight * terms["temporal"]
                 + c.perceptual_weight * terms["perceptual"] + c.energy_weight * terms["energy"])
        return total, {k: v.detach() for k, v in terms.items()}
