"""The affinity filter network (Isik et al. 2021, "Interactive Monte Carlo Denoising using Affinity of Neural
Features"): a small U-Net drives the project's filters. Drawn in the order of :meth:`AffinityDenoiser.forward`:

    demodulate (denoise.common.modulation)  L = (colour - emission) / albedo at input size
    reproject (denoise.common.reproject)    H, c = previous history read with the depth / normal tests; h = length
    gradients (gradient_input)              A-SVGF's lambda from ``reshade`` (denoise/asvgf/gradients.py), read
                                            with the history: h <- h (1 - lambda)^10, alpha0 <- lerp(alpha0, 1, lambda)
    U-Net (input size, 2 levels)            [log L | log H | c | 1/h | albedo | normal | depth (| lambda)] -> per pixel:
                                            features f_k (D per level k), bandwidths b_k, centre weights w_k,
                                            temporal bandwidth b_t and spread s_t, blend offset d
    temporal kernel                         H' = sum_q k_q a_q H_q / sum_q k_q a_q over 3x3 q, a_q = c_q s_t
                                            exp(-b_t |f_0p - f_0q|^2) off the centre, a_p = c_p
    temporal blend                          T = H' + alpha (L - H'),  alpha = max(1 / h, alpha_min) ^ exp(d)
    a-trous level k (step 2^k)              S <- sum_q k_q a_q S_q / sum_q k_q a_q over 5x5 q (B3 spline k_q),
                                            a_q = exp(-b_k |f_kp - f_kq|^2) hit_q, a_p = w_k
    energy (energy_radius r)                T and S keep the light of what they came from: T that of the blend at
                                            alpha0 (``energy_blend``), S that of T; x clamp(sum_window lum ref /
                                            sum_window lum x, 0.8, 1.25) over (2r + 1)^2 windows of surface pixels
                                            (denoise/common/modulation.py keep_light)
    remodulate (denoise.common.modulation)  S x supersampled albedo + emission, at output size (TAAU path when
                                            upscaling): one model serves every scale
    history                                 T (``feedback: temporal``, SVGF's) or S (``output``, the paper's
                                            recursive filter), and h

The prior (initialisation): the head also reads the guide g = [normal, log relative depth, log luminance of the
history where valid, else of this frame] and starts by copying 8 n and 2 z / 2^k into the first 4 of each level's
D feature dimensions (the luminance column starts at 0: a fixed luminance scale cost 3-4 dB on the conformance room
without SVGF's variance normalisation); its weights on the U-Net's features are small (std 1e-2, so gradients
reach every layer from the first step). Untrained, levels 0 and 1 are a geometric edge-stopping a-trous:
exp(-64 |n_p - n_q|^2) ~ (n_p . n_q)^128 (SVGF's sigma_n), log-depth differences scaled down 2x per level (SVGF
scales its depth test by the tap distance); levels 2+ start closed (centre weight exp(4) = 55: nearly the
identity; five open geometric levels overblurred by 4-6 dB); alpha is SVGF's schedule max(1/h, 0.05) on an
unfiltered history (``feedback: temporal``, SVGF's feedback_level -1), the temporal kernel nearly the centre tap
alone (s_t = 0.018). Measured untrained on val96 / the conformance room: within 0.7 dB of SVGF (docs/MODELS.md).
Training moves everything from there.

All history is explicit (:class:`AffinityState`, its tensors declared as the filters' states are, so the export
flattens it generically); ``valid`` 0 means "no history" and one branch-free step serves every frame.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import Tensor, nn

from rtdenoise.denoise.asvgf.gradients import antilag_lambda, filter_gradients, sample_gradients, to_full_res
from rtdenoise.denoise.common.atrous import B3_SPLINE, GAUSS3_VARIANCE
from rtdenoise.denoise.common.color import luminance, sanitize_radiance
from rtdenoise.denoise.common.modulation import demodulate, keep_light, remodulate
from rtdenoise.denoise.common.precision import storer
from rtdenoise.denoise.common.reproject import PrevGeometry, ReprojectConfig, previous_coords, reproject
from rtdenoise.denoise.common.state import carried, select_history, validity
from rtdenoise.denoise.common.taps import Padded
from rtdenoise.frame import Frame

from .blocks import ConvReLU, concat
from .config import AffinityConfig

CHANNELS = ("color", "albedo", "specular_albedo", "emission", "normal", "depth", "motion")
# format-v1 optional G-buffers the network reads where a sequence has them (Cycles has no specular albedo): the
# demodulation (denoise.common.modulation.demodulate) then divides by the diffuse albedo alone
OPTIONAL_CHANNELS = ("specular_albedo",)
GRADIENT_CHANNELS = ("reshade",)  # read when ``gradient_input`` (optional: lambda is 0 without it)
CNN_INPUTS = 15  # log L 3, log H 3, c 1, 1/h 1, albedo 3, normal 3, depth 1 (+ lambda 1 with gradient_input)
GUIDE = 5  # normal 3, depth 1, log luminance 1
GUIDE_SCALE = (8.0, 8.0, 8.0, 2.0, 0.0)  # the prior's feature scales (module docstring)
LUMINANCE_FLOOR = 0.05  # the luminance guide log(1 + lum / 0.05): relative differences above 0.05
TEMPORAL_SPREAD_INIT = -4.0
# the temporal gradients (gradient_input): A-SVGF's defaults (denoise/asvgf/params.py), fixed, not learnt
GRADIENT_ITERATIONS = 3
GRADIENT_SIGMA_N = 128.0
GRADIENT_TOLERANCE = 0.0
HISTORY_SHRINK_POWER = 10.0  # h (1 - lambda)^10 (Q2RTX asvgf_temporal)
OPEN_LEVELS = 2  # untrained, levels from this one on start closed: centre weight exp(4) = 55 (nearly identity)
CLOSED_CENTRE = 4.0  # sigmoid(-4) = 0.018: the untrained temporal kernel is nearly plain reprojection


@dataclass
class AffinityState:
    """What the affinity network carries between frames (input size; the upscaled factors at output size)."""

    illumination: Tensor = carried(("B", 3, "H", "W"), "history: the filtered output (feedback: output) or the "
                                   "temporal blend (linear, demodulated)")
    history: Tensor = carried(("B", 1, "H", "W"), "history length h in frames (1 after a reset, capped)")
    depth: Tensor = carried(("B", 1, "H", "W"), "last frame's sanitised depth (the reprojection depth test)")
    normal: Tensor = carried(("B", 3, "H", "W"), "last frame's sanitised normal")
    hit: Tensor = carried(("B", 1, "H", "W"), "1 where last frame's pixel hit a surface with finite G-buffers")
    jitter: Tensor = carried(("B", 2), "last frame's jitter (input pixels)", dtype="float32")
    factors: Tensor | None = carried(
        ("B", 7, "H", "W"), "supersampled remodulation factors (denoise/common/modulation.py): albedo 0:3, emission "
        "3:6, count 6:7; at output size when upscaling (factors_at_output)", only_if="supersample_factors",
        at_output="factors_at_output", default=None)
    luminance: Tensor | None = carried(("B", 1, "H", "W"), "luminance of last frame's sanitised noisy colour (the "
                                       "temporal gradients' baseline)", only_if="gradient_input", default=None)
    valid: Tensor | None = validity()

    def detach(self) -> "AffinityState":
        return AffinityState(**{f.name: None if getattr(self, f.name) is None else getattr(self, f.name).detach()
                                for f in dataclasses.fields(self)})

    @staticmethod
    def reset(cfg: AffinityConfig, batch: int, in_size: tuple[int, int], out_size: tuple[int, int],
              like: Tensor) -> "AffinityState":
        """The "no history" state (valid 0) for input size and output size (W, H)."""
        w, h = in_size
        fw, fh = out_size if (cfg.factors_at_output and tuple(out_size) != tuple(in_size)) else in_size
        z = lambda c, hh, ww: like.new_zeros(batch, c, hh, ww)  # noqa: E731
        return AffinityState(z(3, h, w), z(1, h, w), z(1, h, w), z(3, h, w), z(1, h, w),
                             torch.zeros(batch, 2, dtype=torch.float32, device=like.device),
                             z(7, fh, fw) if cfg.supersample_factors else None,
                             z(1, h, w) if cfg.gradient_input else None, like.new_zeros(batch, 1, 1, 1))


def tap_kernel(taps: int) -> tuple[float, ...]:
    return B3_SPLINE if taps == 5 else GAUSS3_VARIANCE


def affinity(f_p: Tensor, f_q: Tensor, bandwidth: Tensor) -> Tensor:
    """exp(-b |f_p - f_q|^2) (B, 1, H, W) for features (B, D, H, W): the pairwise feature affinity."""
    return torch.exp(-bandwidth * (f_p - f_q).square().sum(1, keepdim=True))


def atrous_affinity(x: Tensor, features: Tensor, bandwidth: Tensor, centre: Tensor, hit: Tensor, step: int,
                    kernel_1d: tuple[float, ...]) -> Tensor:
    """One a-trous level at ``step`` on ``x`` (B, C, H, W): taps weighted by kernel x affinity x hit_q, the centre
    by kernel x ``centre`` (B, 1, H, W), normalised. Background pixels (``hit`` 0) keep their value."""
    half = len(kernel_1d) // 2
    r = step * half
    px, pf, ph = Padded(x, r), Padded(features, r), Padded(hit, r)
    kc = kernel_1d[half] ** 2
    num = kc * centre * x
    den = kc * centre
    for j in range(-half, half + 1):
        for i in range(-half, half + 1):
            if i == 0 and j == 0:
                continue
            dx, dy = i * step, j * step
            wq = kernel_1d[i + half] * kernel_1d[j + half] * affinity(features, pf.tap(dx, dy), bandwidth) \
                * ph.tap(dx, dy) * hit
            num = num + wq * px.tap(dx, dy)
            den = den + wq
    return num / den.clamp_min(1e-12)


def temporal_kernel(history: Tensor, confidence: Tensor, features: Tensor, bandwidth: Tensor, spread: Tensor
                    ) -> Tensor:
    """3x3 affinity-weighted taps of the reprojected history (B, C, H, W); taps with no history get weight 0 and
    a pixel whose neighbourhood has none gets 0 (its blend weight is then 1)."""
    ph, pc, pf = Padded(history, 1), Padded(confidence, 1), Padded(features, 1)
    k = GAUSS3_VARIANCE
    num = k[1] ** 2 * confidence * history
    den = k[1] ** 2 * confidence
    for j in (-1, 0, 1):
        for i in (-1, 0, 1):
            if i == 0 and j == 0:
                continue
            wq = k[i + 1] * k[j + 1] * spread * pc.tap(i, j) * affinity(features, pf.tap(i, j), bandwidth)
            num = num + wq * ph.tap(i, j)
            den = den + wq
    return num / den.clamp_min(1e-12)


def depth_feature(depth: Tensor, hit: Tensor) -> Tensor:
    """log(1 + z / mean hit z): scale-free depth (models/encoding.py's form), 0 on background."""
    mean = (depth * hit).sum((1, 2, 3), keepdim=True) / hit.sum((1, 2, 3), keepdim=True).clamp_min(1)
    return torch.log1p(depth / mean.clamp_min(1e-6)) * hit


class UNet(nn.Module):
    """Two levels at input size: ConvReLU x2 -> pool -> ConvReLU x2 -> nearest up -> concat -> ConvReLU."""

    def __init__(self, cin: int, width: int):
        super().__init__()
        self.enc1 = nn.Sequential(ConvReLU(cin, width), ConvReLU(width, width))
        self.enc2 = nn.Sequential(ConvReLU(width, 2 * width), ConvReLU(2 * width, 2 * width))
        self.dec1 = ConvReLU(3 * width, width)

    def forward(self, x: Tensor) -> Tensor:
        e1 = self.enc1(x)
        e2 = self.enc2(F.max_pool2d(e1, 2, 2, ceil_mode=True))  # ceil: any size, no padding branch
        up = F.interpolate(e2, scale_factor=2.0, mode="nearest")[..., :e1.shape[-2], :e1.shape[-1]]
        return self.dec1(concat(up, e1))


class AffinityDenoiser(nn.Module):
    def __init__(self, cfg: AffinityConfig):
        super().__init__()
        self.cfg = cfg
        self.unet = UNet(CNN_INPUTS + int(cfg.gradient_input), cfg.width)
        k, d = cfg.levels, cfg.feature_dims
        # head outputs: features k*d | bandwidths k | centre weights k | temporal bandwidth, spread, blend offset
        self.n_out = k * d + 2 * k + 3
        self.head = nn.Conv2d(cfg.width + GUIDE, self.n_out, 1)
        self._init_prior()

    def _init_prior(self) -> None:
        """The head starts as the guide copied into each level's features (module docstring)."""
        k, d, c = self.cfg.levels, self.cfg.feature_dims, self.cfg.width
        with torch.no_grad():
            self.head.weight.normal_(0.0, 1e-2)
            self.head.weight[:, c:] = 0.0
            self.head.bias.zero_()
            for level in range(k):
                for g, s in enumerate(GUIDE_SCALE):
                    s = s / 2 ** level if g == 3 else s
                    self.head.weight[level * d + g, c + g] = s
            for level in range(OPEN_LEVELS, k):
                self.head.bias[k * d + k + level] = CLOSED_CENTRE
            self.head.bias[k * d + 2 * k + 1] = TEMPORAL_SPREAD_INIT

    def forward(self, frame: Frame, state: AffinityState | None, out_size: tuple[int, int] | None = None
                ) -> tuple[Tensor, AffinityState]:
        """One frame at input size (B, C, h, w); ``out_size`` (W, H) defaults to the frame's ``output_size`` extra,
        else the input size. ``state`` None (or ``valid`` 0): no history. Returns (colour (B, 3, Ho, Wo), state)."""
        cfg = self.cfg
        h, w = frame.color.shape[-2:]
        if out_size is not None:
            frame = dataclasses.replace(frame, extras={**frame.extras, "output_size": tuple(out_size)})
        size = frame.extras.get("output_size") or (w, h)
        demod = demodulate(frame, cfg.max_radiance, cfg.albedo_eps, specular_in_albedo=True)
        dtype, guide = demod.compute_dtype, demod.guide
        b = demod.color.shape[0]
        if state is None:
            state = AffinityState.reset(cfg, b, (w, h), size, demod.color)
        ok = state.valid > 0.5

        # reproject the history (garbage in a reset state never reaches arithmetic: zeroed by where first)
        def prev(t: Tensor) -> Tensor:
            t = t.to(dtype)
            return select_history(ok, t, torch.zeros_like(t))

        prev_geometry = PrevGeometry(prev(state.depth), prev(state.normal), prev(state.hit), prev(state.jitter))
        motion = frame.motion if frame.motion is not None else torch.zeros_like(demod.color[:, :2])
        coords = previous_coords(motion, frame.jitter, prev_geometry.jitter).to(dtype)
        packed = [prev(state.illumination), prev(state.history)]
        if cfg.gradient_input:
            packed.append(self._lambda_prev(frame, prev(state.luminance), prev_geometry))
        hist, conf = reproject(coords, guide, prev_geometry, concat(*packed), ReprojectConfig())
        conf = select_history(ok, conf, torch.zeros_like(conf))
        hist = select_history(ok, hist, torch.zeros_like(hist))
        hist_illum, hist_len = hist[:, :3], hist[:, 3:4].clamp_min(0)
        antilag = hist[:, 4:5].clamp(0, 1) * conf if cfg.gradient_input else None
        if antilag is not None:  # A-SVGF's history shrink (denoise/svgf/reproject.py temporal_accumulate)
            hist_len = hist_len * (1 - antilag) ** HISTORY_SHRINK_POWER
        length = conf * torch.clamp(hist_len + 1, max=float(cfg.max_history)) + (1 - conf)

        # the U-Net and its head
        illum = demod.illumination
        z = depth_feature(guide.depth, guide.hit)
        lum = luminance(torch.where(conf > 0, hist_illum, illum)).clamp_min(0)
        guide_features = concat(guide.normal, z, torch.log1p(lum / LUMINANCE_FLOOR))
        x = concat(torch.log1p(illum), torch.log1p(hist_illum.clamp_min(0)), conf, 1 / length,
                   torch.where(guide.hit > 0, demod.factor, torch.zeros_like(demod.factor)), guide.normal, z,
                   *([] if antilag is None else [antilag]))
        wdtype = self.head.weight.dtype
        y = self.head(concat(self.unet(x.to(wdtype)), guide_features.to(wdtype))).to(dtype)
        y = torch.nan_to_num(y, nan=0.0, posinf=0.0, neginf=0.0)
        k, d = cfg.levels, cfg.feature_dims
        features = y[:, :k * d].clamp(-1e3, 1e3).split(d, 1)
        bandwidths = torch.exp(y[:, k * d:k * d + k].clamp(-8, 8)).split(1, 1)
        centres = torch.exp(y[:, k * d + k:k * d + 2 * k].clamp(-8, 8)).split(1, 1)
        t_bandwidth, t_spread, blend = y[:, k * d + 2 * k:].split(1, 1)

        # temporal: 3x3 affinity kernel on the reprojected history, learned blend
        history = temporal_kernel(hist_illum, conf, features[0], torch.exp(t_bandwidth.clamp(-8, 8)),
                                  torch.sigmoid(t_spread))
        alpha0 = torch.maximum(1 / length, torch.full_like(length, cfg.alpha_min))
        if antilag is not None:  # A-SVGF's alpha (1 - lambda) alpha + lambda
            alpha0 = alpha0 + antilag * (1 - alpha0)
        alpha = alpha0 ** torch.exp(blend.clamp(-4, 4))  # alpha0 = 1 (no history) stays 1
        temporal = history + alpha * (illum - history)
        if cfg.energy_radius > 0 and cfg.energy_blend:  # the learnt blend weight against the schedule it scales
            temporal = keep_light(temporal, history + alpha0 * (illum - history), guide.hit, cfg.energy_radius)

        # spatial: a-trous levels of feature-affinity taps
        filtered = temporal
        kernel = tap_kernel(cfg.taps)
        for level in range(k):
            filtered = atrous_affinity(filtered, features[level], bandwidths[level], centres[level], guide.hit,
                                       2 ** level, kernel)

        if cfg.energy_radius > 0:
            filtered = keep_light(filtered, temporal, guide.hit, cfg.energy_radius)

        out, factor_state = remodulate([filtered], [demod.factor], demod.emission, demod.color, guide.hit,
                                       cfg.albedo_eps, frame, cfg,
                                       None if state.factors is None else state.factors.to(dtype), conf, ok,
                                       guide, prev_geometry)
        store = storer(demod.dtype)
        keep = filtered if cfg.feedback == "output" else temporal
        jitter = (frame.jitter if frame.jitter is not None else torch.zeros(b, 2)).to(torch.float32)
        new_state = AffinityState(store(keep), store(length), store(guide.depth), store(guide.normal),
                                  store(guide.hit), jitter.detach(),
                                  None if factor_state is None else store(factor_state),
                                  store(luminance(demod.color)) if cfg.gradient_input else None,
                                  torch.ones_like(state.valid))
        return store(out), new_state

    def _lambda_prev(self, frame: Frame, prev_luminance: Tensor, prev_geometry: PrevGeometry) -> Tensor:
        """A-SVGF's antilag lambda (B, 1, H, W) on the previous frame's grid, from ``reshade`` (0 without it, and
        where there is no history: the previous hit mask is 0 there, so no stratum has a gradient sample)."""
        if frame.reshade is None:
            return torch.zeros_like(prev_luminance)
        l_re = luminance(sanitize_radiance(frame.reshade.to(prev_luminance.dtype), self.cfg.max_radiance))
        grad, geo = sample_gradients(l_re, prev_luminance, prev_geometry)
        grad = filter_gradients(grad, geo, GRADIENT_ITERATIONS, GRADIENT_SIGMA_N)
        return to_full_res(antilag_lambda(grad, GRADIENT_TOLERANCE, True), prev_luminance.shape[-2:])


def macs_per_output_pixel(model: AffinityDenoiser, in_size: tuple[int, int] = (64, 64), scale: float = 1.0
                          ) -> dict[str, float]:
    """Multiply-accumulates per output pixel: the convolutions (counted with hooks on a real forward) and the
    filter taps (counted from the code: per tap, D subtractions + D multiply-adds for |f_p - f_q|^2, 1 for the
    bandwidth, 1 exp, 2 for kernel x hit, 3 + 1 for the weighted sum and the normaliser), the reprojection
    (4 bilinear + 9 fallback taps of 4 history channels and 5 geometry tests), the temporal gradients
    (gradient_input) and the remodulation.
    Returns {"cnn", "filters", "total"} per output pixel."""
    total = [0]

    def hook(mod, inp, out):
        kk = mod.kernel_size[0] * mod.kernel_size[1]
        total[0] += out.shape[-1] * out.shape[-2] * kk * mod.in_channels * mod.out_channels // mod.groups

    hooks = [m.register_forward_hook(hook) for m in model.modules() if isinstance(m, nn.Conv2d)]
    w, h = in_size
    from .network import dummy_frame

    frame = dummy_frame(None, w, h)
    wo, ho = int(w * scale + 0.5), int(h * scale + 0.5)
    with torch.no_grad():
        model(frame, None, (wo, ho))
    for hk in hooks:
        hk.remove()
    cfg = model.cfg
    per_tap = 2 * cfg.feature_dims + 1 + 1 + 2 + 4
    per_input_pixel = (cfg.levels * (cfg.taps ** 2 - 1) * per_tap  # a-trous levels
                       + 8 * (per_tap + 1)  # temporal kernel (its taps also read the confidence)
                       + 13 * (4 + 10)  # reprojection: 4 bilinear + 9 fallback taps, history + tests
                       + 40  # demodulation, blend, feature and parameter maps
                       # gradient_input, per 3x3 stratum: the 9-way brightest pick, 3 a-trous iterations of 9 taps
                       # (~16 each: depth, normal and validity weights), lambda; and the luminance
                       + ((9 * 3 + 3 * 9 * 16 + 10) / 9 + 5 if cfg.gradient_input else 0)
                       # energy_radius, per rescale (the a-trous output; the temporal blend with energy_blend): two
                       # luminances, two separable box sums of 2 x (2r + 1) taps, the ratio
                       + ((1 + int(cfg.energy_blend)) * (2 * 3 + 2 * 2 * (2 * cfg.energy_radius + 1) + 6)
                          if cfg.energy_radius > 0 else 0))
    upscaled = (wo, ho) != (w, h)
    # remodulation: TAAU gather of 7 factor channels (2 x 3 taps) + bicubic of the illumination (16 x 3) + the
    # blend at output size; at input size the factors' 3x3 box statistics (2 x 9 x 6) and their blend
    per_output_pixel = 2 * 3 * 7 + 16 * 3 + 30 if upscaled else 2 * 9 * 6 + 30
    if upscaled and cfg.factor_energy_radius > 0:  # keep_light of the remodulated light, at output size
        per_output_pixel += 3 * 3 + 16 * 3 + 2 * 3 + 2 * 2 * (2 * cfg.factor_energy_radius + 1) + 6
    filters = per_input_pixel * (w * h) / (wo * ho) + per_output_pixel
    cnn = total[0] / (wo * ho)
    return {"cnn": cnn, "filters": filters, "total": cnn + filters}
