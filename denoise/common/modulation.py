"""Demodulation and remodulation, one entry each way for every method: :func:`demodulate` reads a frame into the
illumination a filter smooths, :func:`remodulate` puts the albedo and emission back, at the output size.

Demodulation (SVGF sec. 4; Falcor SVGFPass): illumination = (colour - emission) / max(factor, eps), the factor the
surface's albedo (plus its specular albedo with ``specular_in_albedo``), 1 on background, whose colour is kept as
seen. ReLAX demodulates by NRD's diffuse and specular factors instead (relax/demodulate.py) and comes back through
the same :func:`remodulate` with its two signals.

Remodulation with supersampled factors: the albedo (and emission) a filter multiplies back in, averaged over frames.

Why: the 1-spp inputs are jittered, and the references are pixel-area averages. A pixel on an albedo edge (a
checker, a texture, a silhouette) or on an emitter's rim sees one side or the other from frame to frame. The
filters demodulate, denoise the smooth illumination, and remodulate with the factor of *this* frame's sample: the
output keeps that aliasing whatever the filter does (on the val diffuse box 60 % of SVGF's squared error sat within
2 px of the ceiling light; on the disocclusion family's checker wall SVGF scored 18.2 dB). A temporal filter
already follows each surface over frames; here it also accumulates the factors themselves, so they converge to the
pixel's footprint average, as the history of the illumination converges to its mean:

    prev     = read of the previous accumulated factors at  pixel centre + motion  (off screen: none;
               bicubic with factor_history_bicubic, else bilinear: :func:`read_history`)
    prev     = clamp(prev, mean +- box_sigma * std of the current 3x3 factors)   (YCoCg; the current pixel inside)
    n        = valid * (n_prev + 1) + (1 - valid)   frames accumulated; valid: the filter's reprojection confidence
    alpha    = max(factor_alpha, 1 / n)
    factors  = lerp(prev, current, alpha)

The count n is the factors' own (the last channel of their state), not the filter's history length: A-SVGF
shrinks its history when the lighting changes, which says nothing about the albedo.

It is TAA (Falcor's alpha 0.1 and colour-box sigma 1) applied to the noise-free factors only, before the
remodulation: the clamp stops ghosts at disocclusions and lets an emitter that switches off go dark at once (its
3x3 box holds only zeros). Static factors are a fixed point, so constant inputs and an exact reference stay as they
are. Not in the SVGF paper, Falcor or NRD, which remodulate with the current frame and leave the aliasing to a TAA
or DLSS pass that follows (rtdenoise.denoise.taa); ``supersample_factors: false`` gives their form.

Emission is accumulated the same way with two differences (measured on glass_shelf_x1 and small_lights_x1,
docs/DENOISERS.md "Emission history of small and moving emitters"): its box is the 3x3 min/max of this frame's
emission, not mean +- sigma (a few bright samples among dark ones have mean + sigma far below their value, so a
mostly covered pixel whose own sample missed was clamped down every frame); and where a pixel moves by
``emission_surface_motion`` px or more, its emission history is read per surface (bilinear taps that pass the
reprojection tests with the object id, :func:`surface_read`): a plain bilinear read there smears a small emitter over
its neighbours every frame and the box cuts the smeared tails, so the emitter lost light each frame (its
accumulated emission fell from 7600 to ~4100 in 16 frames against 7600 a frame in the input).

Upscaling (output larger than input): accumulated at input size, the factors converge to the *input* pixel's
footprint, and the bicubic upsample of the remodulated colour cannot bring back the detail of the output grid.
There :func:`remodulate_at_output` accumulates them at output size, TAAU-style: each output pixel takes this
frame's 3x3 input samples around its centre, weighted by exp(-2.29 d^2) (d: the distance in output pixels, UE4
TAAU's fit of a Blackman-Harris window), and blends them in with that weight, so over the jitter sequence every
output pixel gathers its own footprint; the denoised illumination (smooth: no texture) is upsampled and
multiplied in at output size. The background is one more factor (albedo 0, "emission" = the colour seen), so
silhouettes are supersampled as well.

Near a small emitter (at most two emitting samples in the 3x3) the emission at output size is held instead of
blended (``emission_sample_hold``, :func:`hold_emission`; docs/DENOISERS.md "Emission of sub-pixel emitters at
2x"): a sample inside the output pixel replaces it, elsewhere its history is kept, read with the emitter's motion
(the wall's drags it off the emitter) and clamped to this frame's 3x3 min/max. Blended, a lamp smaller than an
input pixel is clamped to 0 by every frame that misses it and comes back a tenth per hit (small_lights_x2 lost a
third of its light; glass_shelf_x2 a fifth, through the wall's motion).

With several factors (ReLAX's diffuse and specular) a surface may lack a lobe: a mirror has no diffuse one, a matte
wall no specular one, and the factor there is a placeholder. With ``factor_presence`` such samples are left out of
that factor's accumulation (:func:`lobe_presence`): the filtered signal of a mirror's rim already holds the share of
the wall it sees, and averaging the placeholder into the factor would count that share twice (docs/DENOISERS.md
"Factors of absent lobes").
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import Tensor

from rtdenoise.frame import Frame
from rtdenoise.resample import finite_motion, warp_previous_output

from .color import lerp, luminance, rgb_to_ycocg, sanitize_radiance, ycocg_to_rgb
from .gbuffer import Guide, make_guide
from .inputs import output_size
from . import precision
from .firefly import clamp_fireflies
from .reproject import PrevGeometry, ReprojectConfig, previous_coords, reproject
from .state import select_history
from .taps import Padded, box_bounds, box_clamp, box_mean, box_sum, window_mean
from .upsample import size_ratio, to_output_size, upscales


@dataclass
class Demodulated:
    """A frame read for filtering (what :func:`demodulate` returns), in the compute dtype."""

    color: Tensor  # sanitised radiance (B, 3, H, W): kept as seen on the background
    emission: Tensor | None  # None when the scene has no emission (nothing to subtract or add back)
    factor: Tensor  # demodulation factor (B, 3, H, W): albedo on hits, 1 on background
    illumination: Tensor  # (color - emission) / max(factor, eps): what the filter smooths
    guide: Guide
    dtype: torch.dtype  # the frame's storage dtype
    compute_dtype: torch.dtype


def sanitize_albedo(albedo: Tensor) -> Tensor:
    return torch.nan_to_num(albedo, nan=0.0, posinf=1.0, neginf=0.0).clamp(0.0, 1.0)


def divide_by_factor(radiance: Tensor, factor: Tensor, eps: float) -> Tensor:
    """radiance / max(factor, eps): the inverse of the remodulation's product with the same eps (energy kept)."""
    return radiance / factor.clamp_min(eps)


def demodulate(frame: Frame, max_radiance: float, albedo_eps: float, need_position: bool = False,
               specular_in_albedo: bool = False, firefly_ratio: Tensor | float | None = None,
               firefly_keep_window: float = 0.0) -> Demodulated:
    """The one entry in: illumination = (color - emission) / max(albedo, albedo_eps) (SVGF sec. 4).

    With ``specular_in_albedo`` (and ``specular_albedo`` loaded) the factor is albedo + specular_albedo, the
    surface's total directional albedo: a metal has diffuse albedo 0, and the 1e-3 floor would amplify its
    radiance 1000x (moments ~1e6: they overflow a 16-bit history and swamp the luminance weights).
    Emission is only read when the frame carries it (the runner loads it only when ``contents.emission``).
    ``firefly_ratio``: the illumination's firefly clamp (:func:`.firefly.clamp_fireflies`; None: none), keeping
    the excess of samples clipped by at most ``firefly_keep_window`` x their bound (0: none kept).
    """
    frame.require("color")
    dtype = frame.color.dtype
    compute_dtype = precision.compute_dtype(dtype)
    color = sanitize_radiance(frame.color.to(compute_dtype), max_radiance)
    guide = make_guide(frame, compute_dtype, need_position=need_position)
    emission = None
    if frame.emission is not None:
        emission = sanitize_radiance(frame.emission.to(compute_dtype), max_radiance) * guide.hit
    if frame.albedo is not None:
        albedo = sanitize_albedo(frame.albedo.to(compute_dtype))
        if specular_in_albedo and frame.specular_albedo is not None:
            albedo = (albedo + sanitize_albedo(frame.specular_albedo.to(compute_dtype))).clamp_max(1.0)
        factor = torch.where(guide.hit > 0, albedo, torch.ones_like(color))
    else:
        factor = torch.ones_like(color)
    signal = color if emission is None else (color - emission).clamp_min(0)
    illumination = divide_by_factor(signal, factor, albedo_eps)
    if firefly_ratio is not None:
        illumination = clamp_fireflies(illumination, guide.hit, firefly_ratio, keep_window=firefly_keep_window)
    return Demodulated(color, emission, factor, illumination, guide, dtype, compute_dtype)


def _ycocg(x: Tensor) -> Tensor:
    """Each RGB triple of a packed (B, 3k, H, W) tensor in YCoCg (and back with :func:`_rgb`)."""
    return torch.cat([rgb_to_ycocg(t) for t in x.split(3, 1)], 1)


def _rgb(x: Tensor) -> Tensor:
    return torch.cat([ycocg_to_rgb(t) for t in x.split(3, 1)], 1)


# the emission is held (:func:`hold_emission`) where the nearest sample's 3x3 has at most this many emitting
# samples: an emitter about an input pixel wide or smaller; 1 missed glass_shelf_x2's emitter (SVGF energy 0.81),
# 4 reached a large light's rim (diffuse box -0.5 dB; docs/DENOISERS.md "Emission of sub-pixel emitters at 2x")
HOLD_MAX_EMITTING = 2.0
# emission_change's floor (ReLAX on val96, energy): 0.35 restarts glossy_gallery_x2's lamp rims under the orbit
# (0.967), 0.8 brings the light switch back slower (0.977); 0.65: 0.970 and 0.991 (docs/DENOISERS.md "A lamp that
# switches on at 2x")
EMISSION_CHANGE_FLOOR = 0.65
MAX_COUNT = 1024.0  # the count only sets alpha = 1 / n until 1 / n < factor_alpha: any cap above 1 / 0.01 is exact


def fresh_state(factors: Tensor) -> Tensor:
    """The state of factors seen for the first time: the factors and a count of 1."""
    return torch.cat([factors, torch.ones_like(factors[:, :1])], 1)


@dataclass
class EmissionHistory:
    """How :func:`supersample_factors` treats the emission (the last 3 factor channels); None: as the albedo."""

    minmax_box: bool  # clamp to the 3x3 min/max of this frame's emission (else the albedo's mean +- sigma box)
    surface_motion: float  # at this motion (input px) or more, read the history per surface (``read``)
    read: "callable | None" = None  # previous state -> (read per surface (B, C + 1, H, W), confidence (B, 1, H, W))


def surface_read(guide: Guide, prev: PrevGeometry, motion: Tensor, params):
    """The per-surface read of the factors' state: bilinear taps at pixel centre + motion that pass the filter's
    reprojection tests (depth, normal) and, where both frames carry it, the object id (a 2-px emitter has a
    depth fwidth as large as its depth step to the wall, so the depth test alone accepts the wall), renormalised;
    else the 3x3 search (common/reproject.py). Returns a function previous state -> (state read, confidence)."""
    cfg = ReprojectConfig(params.depth_tolerance, params.normal_tolerance, params.temperature, True,
                          params.fallback_3x3)

    def read(state: Tensor) -> tuple[Tensor, Tensor]:
        coords = previous_coords(motion, None, None).to(state.dtype)  # the factors stand for the pixel's area
        return reproject(coords, guide, prev, state, cfg)

    return read


def supersample_factors(factors: Tensor, previous: Tensor | None, motion: Tensor | None, valid: Tensor,
                        hit: Tensor, alpha, box_sigma, emission: EmissionHistory | None = None,
                        history_mode: str = "bilinear", presence: list[Tensor] | None = None
                        ) -> tuple[Tensor, Tensor]:
    """Accumulate ``factors`` (B, C, H, W) over frames (module docstring).

    ``previous``: the last call's state (B, C + 1, H, W), or None (first frame, or the scene's channels changed);
    ``motion`` (B, 2, H, W) input pixels, previous minus current position (None: a static view); ``valid``
    (B, 1, H, W) in [0, 1] the filter's reprojection confidence this frame; ``hit`` (B, 1, H, W) 1 on surfaces
    (the box statistics use surface pixels only: background factors are placeholders). ``emission``: the last 3
    channels are emission, treated as :class:`EmissionHistory` says (None: like the others). ``history_mode``: how
    the history is read at its reprojected position (:func:`read_history`). ``presence``: (B, 1, H, W) per RGB
    factor (``factors`` then holds those, and the emission only with ``emission``), 1 where this frame's sample
    has that factor's lobe (:func:`lobe_presence`): a sample without it leaves the factor's history as it is
    (None: every sample counts).

    Returns (factors to remodulate with (B, C, H, W), new state (B, C + 1, H, W): factors and count).
    """
    if previous is None or previous.shape[1] != factors.shape[1] + 1:
        return factors, fresh_state(factors)
    m = torch.zeros_like(factors[:, :2]) if motion is None else finite_motion(motion.to(factors.dtype))
    warped, on = read_history(previous.to(factors.dtype), m, 1.0, history_mode)
    keep = valid * on * hit  # off screen, rejected by the filter's reprojection, or background: start afresh
    n = keep * (warped[:, -1:].clamp(0, MAX_COUNT - 1) + 1) + (1 - keep)
    # the box in YCoCg (TAA's space): a grey checker's chroma box is tight, so a red object's albedo that slid
    # off it is clamped away although each RGB channel of it lies inside the checker's wide RGB box
    prev = _rgb(box_clamp(_ycocg(warped[:, :-1]), _ycocg(factors), 1, box_sigma, hit))
    a = torch.maximum(1 / n, alpha * torch.ones_like(n))  # alpha: a float or a 0-dim tensor (an ONNX input)
    if presence is not None:
        # without the lobe the history is kept, unless there is none to keep (a fresh start takes this frame's)
        a = torch.cat([(a * (p + (1 - p) * (1 - keep))).expand(-1, 3, -1, -1) for p in presence]
                      + ([] if emission is None else [a.expand(-1, 3, -1, -1)]), 1)
    out = prev + a * (factors - prev)
    if emission is None:
        return out, torch.cat([out, n], 1)
    k = factors.shape[1] - 3
    now, prev_e, n_e = factors[:, k:], warped[:, k:-1], n
    if emission.read is not None:  # moving pixels: the history of this sample's surface only
        surface, conf = emission.read(previous.to(factors.dtype))
        moving = (torch.sqrt(m[:, :1] * m[:, :1] + m[:, 1:2] * m[:, 1:2]) >= emission.surface_motion).to(m.dtype)
        keep_s = conf * hit
        prev_e = lerp(prev_e, surface[:, k:-1], moving)
        n_e = lerp(n, keep_s * (surface[:, -1:].clamp(0, MAX_COUNT - 1) + 1) + (1 - keep_s), moving)
    if emission.minmax_box:
        lo, hi = box_min_max(now, hit)
        prev_e = torch.minimum(torch.maximum(prev_e, lo), hi)
    else:
        prev_e = _rgb(box_clamp(_ycocg(prev_e), _ycocg(now), 1, box_sigma, hit))
    a_e = torch.maximum(1 / n_e, alpha * torch.ones_like(n_e))
    out = torch.cat([out[:, :k], prev_e + a_e * (now - prev_e)], 1)
    return out, torch.cat([out, n], 1)


def history_mode(params) -> str:
    """The factors' history read of a method's ``params`` (``factor_history_bicubic``; without the field: bilinear,
    the form the committed networks were trained with)."""
    return "bicubic" if getattr(params, "factor_history_bicubic", False) else "bilinear"


def read_history(previous: Tensor, motion: Tensor, scale, mode: str) -> tuple[Tensor, Tensor]:
    """The factors' state (B, C, H, W) read at pixel centre + ``motion`` x ``scale`` (:func:`warp_previous_output`):
    ``mode`` "bilinear", or "bicubic" (Keys, a = -0.75, as UE4's TAA reads its history with Catmull-Rom: a bilinear
    read at a fractional offset blurs the history every frame, so a small emitter's light spreads into neighbours
    whose box clamp cuts it, and textures and the background seen soften), clamped at 0 (its negative lobes)."""
    warped, on = warp_previous_output(previous, motion, scale, mode=mode)
    return (warped.clamp_min(0) if mode == "bicubic" else warped), on


def box_min_max(x: Tensor, hit: Tensor) -> tuple[Tensor, Tensor]:
    """Per channel, the min and max of ``x`` (B, C, H, W) over the 3x3 box's surface pixels (``hit``; the pixel
    itself always counts)."""
    big = torch.finfo(x.dtype).max
    pad = Padded(torch.cat([torch.where(hit > 0, x, -big), torch.where(hit > 0, x, big)], 1), 1)
    c = x.shape[1]
    taps = [pad.tap(dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
    hi = torch.stack([t[:, :c] for t in taps]).amax(0)
    lo = torch.stack([t[:, c:] for t in taps]).amin(0)
    return torch.minimum(lo, x), torch.maximum(hi, x)


def hold_emission(emission: Tensor, hit: Tensor, previous: Tensor, motion: Tensor, keep: Tensor, start: Tensor,
                  sample: Tensor, inside: Tensor, index: Tensor, out_size: tuple[int, int], scale: Tensor,
                  clamp: bool = True, history_mode: str = "bilinear") -> Tensor:
    """The emission at output size (B, 3, Ho, Wo) held per output pixel (docs/DENOISERS.md "Emission of
    sub-pixel emitters at 2x"): the sample that falls inside the pixel replaces its history, which elsewhere is
    kept, read with the motion of the brightest emitter in the nearest sample's 3x3 (:func:`emitter_motion`) and
    clamped to the min/max of that 3x3's emission (``emission`` (B, 3, H, W): the colour seen on the
    background, ``hit`` (B, 1, H, W) at input size; ``previous`` (B, 3, Ho, Wo) the last held emission, ``motion`` (B, 2, H, W) input px, ``keep``
    (B, 1, Ho, Wo) the history's confidence, ``start`` the fresh start where there is none; ``sample`` the nearest
    sample's emission at each output pixel and ``inside`` (B, 1, Ho, Wo) where it lies inside the pixel
    (:func:`samples_inside`); ``index`` the nearest sample's flat index (:func:`reconstruct_at_output`)).
    ``clamp`` false: the kept history is not clamped (``emission_hold_clamp``).

    Blending a 1-spp frame into the history as the factors are (alpha ~0.1 of a weight ~0.34 on average) cannot
    keep an emitter smaller than an input pixel: every frame whose samples all miss it clamps its history to
    the wall's 0, and the next hit brings back a tenth. A held sample is the pixel's own area average in
    expectation (the reference's), and sharp: no 3x3 kernel spreads a 400x bright lamp over its neighbours.
    """
    warped, _ = read_history(previous, _gather(emitter_motion(emission, hit, motion), index, out_size), scale,
                             history_mode)
    if clamp:  # the box of every sample that ``start`` mixes (the background's colour too): a static view is a fixed point
        lo, hi = (_gather(t, index, out_size) for t in box_min_max(emission, torch.ones_like(hit)))
        warped = torch.minimum(torch.maximum(warped, lo), hi)
    return lerp(lerp(start, warped, keep), sample, inside)


def emission_change(now: Tensor, prev: Tensor, hit: Tensor) -> Tensor:
    """(B, 1, Ho, Wo) in [0, 1]: how much the emission at output size changed against its history, from
    lambda = |sum now - sum prev| / max(both) over the 3x3 box of surface output pixels (``hit``; A-SVGF's
    normalised temporal gradient, here of the noise-free emission), rescaled so that lambda at or below
    ``EMISSION_CHANGE_FLOOR`` (a rim's jitter aliasing) gives 0 and 1 stays 1."""
    s_now = box_sum(now.sum(1, keepdim=True) * hit, 1)
    s_prev = box_sum(prev.sum(1, keepdim=True) * hit, 1)
    lam = (s_now - s_prev).abs() / torch.maximum(s_now, s_prev).clamp_min(1e-6) * hit
    return ((lam - EMISSION_CHANGE_FLOOR) / (1 - EMISSION_CHANGE_FLOOR)).clamp(0, 1)


def emitter_motion(emission: Tensor, hit: Tensor, motion: Tensor) -> Tensor:
    """Per input pixel, the motion (B, 2, H, W) of the brightest emitting surface sample of its 3x3 (its own
    where none emits): the pixels around a small emitter follow it, not the wall behind it (UE4 TAA's
    closest-depth dilation, by emission)."""
    lum = torch.where(hit > 0, emission.amax(1, keepdim=True), torch.zeros_like(hit))
    offsets = [(0, 0)] + [(dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if (dx, dy) != (0, 0)]
    pad_l, pad_m = Padded(lum, 1), Padded(motion, 1)
    lums = torch.stack([pad_l.tap(dx, dy) for dx, dy in offsets])  # (9, B, 1, H, W), the pixel itself first
    best = lums.argmax(0, keepdim=True)  # ties (no emitter: all 0) take the first, the pixel itself
    motions = torch.stack([pad_m.tap(dx, dy) for dx, dy in offsets])
    return motions.gather(0, best.expand(1, -1, 2, -1, -1))[0]


PRESENCE_MIN = 1e-3  # a lobe coefficient (albedo, specular albedo) below this reflects nothing worth a factor
PRESENCE_FLOOR = 0.05  # at output size, the weight of a sample without the lobe in the lobe's reconstruction


def lobe_presence(coefficient: Tensor, total: Tensor, signal: Tensor | None = None) -> Tensor:
    """(B, 1, H, W) 0 where a surface reflects through other lobes only: this lobe's coefficient (B, 3, H, W) (the
    albedo it reflects with) at most PRESENCE_MIN in every channel while the surface's ``total`` is not (the
    diffuse lobe of a mirror or a metal, the specular lobe of a matte surface), and the lobe's ``signal`` (B, 3, H, W;
    None: not tested) is 0 there; its factor is then a placeholder. 1 elsewhere: a black surface (the filters blur
    its zeros and its neighbours' light into each other on one plane, and that blur keeps the black surface's own
    small factor), and a sample whose signal holds light although its coefficient says none (a producer without the
    diffuse/specular split puts every lobe's light in one signal) (docs/DENOISERS.md "Factors of absent lobes")."""
    reflects = lambda x: x.amax(1, keepdim=True) > PRESENCE_MIN  # noqa: E731
    present = reflects(coefficient) | ~reflects(total)
    if signal is not None:
        present = present | (signal.amax(1, keepdim=True) > 0)
    return present.to(coefficient.dtype)


def fill_absent(factor: Tensor, present: Tensor, hit: Tensor, source: Tensor | None = None) -> Tensor:
    """``factor`` (B, 3, H, W), but on a surface pixel (``hit``) whose lobe is absent (``present`` 0) moved towards
    the mean factor of the surface samples of its 3x3 that have the lobe (``source``, default ``present``) by the
    square root of their share of the 3x3 (none: its own). Not the whole way: light the filters leak into the absent
    lobe of a pixel shows at that factor (with the whole way, 20 fireflies injected into the conformance room's
    diffuse signal changed 1.001 % of its pixels, tests/test_denoise_stability.py asks 1 %)."""
    w = (present if source is None else source) * hit
    n = box_sum(w, 1)
    filled = factor + (box_sum(factor * w, 1) / n.clamp_min(1e-8) - factor) * torch.sqrt(n / 9)
    return torch.where((present > 0) | (hit <= 0) | (n <= 0), factor, filled)


def samples_inside(out_size: tuple[int, int], jitter: Tensor | None, like: Tensor) -> Tensor:
    """(B, 1, Ho, Wo): 1 where this frame's nearest sample (input pixel i at i + 0.5 + jitter) lies inside the
    output pixel, 0 elsewhere (at 2x one output pixel in four)."""
    b, _, h, w = like.shape
    wo, ho = out_size
    j = torch.zeros(b, 2, dtype=like.dtype, device=like.device) if jitter is None else jitter.to(like)
    axes = []
    for n_in, n_out, a in ((w, wo, 0), (h, ho, 1)):
        s = n_out / n_in
        q = (torch.arange(n_out, dtype=like.dtype, device=like.device) + 0.5) / s - j[:, a].view(-1, 1)
        d = (q - torch.floor(q).clamp(0, n_in - 1) - 0.5) * s  # the sample's offset from the centre, output px
        axes.append((d.abs() < 0.5).to(like.dtype))
    return axes[1].view(b, 1, ho, 1) * axes[0].view(b, 1, 1, wo)


def reconstruct_at_output(x: Tensor, out_size: tuple[int, int], jitter: Tensor | None
                          ) -> tuple[Tensor, Tensor, Tensor]:
    """This frame's samples of ``x`` (B, C, H, W) at each output pixel of ``out_size`` (W, H), TAAU-style.

    Input pixel i has its sample at i + 0.5 + jitter (format v1). Each output pixel takes the 3x3 input samples
    around the nearest one, weighted by exp(-2.29 d^2) with d the sample's distance in output pixels (UE4 TAAU's
    fit of a Blackman-Harris window). Returns (the weighted mean (B, C, Ho, Wo), the total weight capped at 1
    (B, 1, Ho, Wo): how much this frame says about the pixel, the flat index (B, 1, Ho * Wo) of the nearest
    sample). The weight is a product of one factor per axis, so the 3x3 filter runs as two 3-tap passes.
    """
    b, _, h, w = x.shape
    wo, ho = out_size
    j = torch.zeros(b, 2, dtype=x.dtype, device=x.device) if jitter is None else jitter.to(x)
    (ix, wx), (iy, wy) = (_axis_taps(n_in, n_out, j[:, a]) for n_in, n_out, a in ((w, wo, 0), (h, ho, 1)))
    rows = sum(wx[k].view(b, 1, 1, wo) * x.gather(3, ix[k].view(b, 1, 1, wo).expand(-1, x.shape[1], h, -1))
               for k in range(3))  # (B, C, H, Wo)
    out = sum(wy[k].view(b, 1, ho, 1) * rows.gather(2, iy[k].view(b, 1, ho, 1).expand(-1, x.shape[1], -1, wo))
              for k in range(3))
    total = wy.sum(0).view(b, 1, ho, 1) * wx.sum(0).view(b, 1, 1, wo)
    nearest = (iy[1].view(b, ho, 1) * w + ix[1].view(b, 1, wo)).reshape(b, 1, -1)
    return out / total.clamp_min(1e-8), total.clamp_max(1.0), nearest


def _axis_taps(n_in: int, n_out: int, jitter: Tensor) -> tuple[Tensor, Tensor]:
    """Along one axis: the input indices (3, B, n_out) of the nearest sample and its two neighbours (clamped), and
    their weights exp(-2.29 d^2) (3, B, n_out), d in output pixels; 0 for a neighbour outside the image."""
    s = n_out / n_in
    q = (torch.arange(n_out, dtype=jitter.dtype, device=jitter.device) + 0.5) / s - jitter.view(-1, 1)
    i0 = torch.floor(q).clamp(0, n_in - 1)
    idx, wts = [], []
    for o in (-1, 0, 1):
        i = i0 + o
        inside = ((i >= 0) & (i <= n_in - 1)).to(q.dtype)
        d = (q - i - 0.5) * s
        idx.append(i.clamp(0, n_in - 1).long())
        wts.append(torch.exp(-2.29 * d * d) * inside)
    return torch.stack(idx), torch.stack(wts)


def _gather(x: Tensor, index: Tensor, out_size: tuple[int, int]) -> Tensor:
    b, c = x.shape[:2]
    return x.flatten(2).gather(2, index.expand(b, c, -1)).view(b, c, out_size[1], out_size[0])


def accumulates_at_output(params, like: Tensor, out_size: tuple[int, int] | None) -> bool:
    """Whether a method (SVGF, A-SVGF, ReLAX ``params``) accumulates its factors at ``out_size`` this frame:
    supersampled, ``factors_at_output`` and an output larger than ``like`` (B, C, H, W)."""
    return bool(params.supersample_factors and params.factors_at_output) and upscales(like, out_size)


def remodulate_at_output(illuminations: list[Tensor], factors: list[Tensor], emission: Tensor | None, color: Tensor,
                        hit: Tensor, eps: float, previous: Tensor | None, motion: Tensor | None, valid: Tensor,
                        jitter: Tensor | None, out_size: tuple[int, int], alpha, box_sigma,
                        history_ok: Tensor | None = None, illumination_jitter: Tensor | None = None,
                        emission_hold: bool = False, emission_hold_clamp: bool = True,
                        history_mode: str = "bilinear", emission_restart: bool = False,
                        factor_energy_radius: int = 0, presence: list[Tensor] | None = None
                        ) -> tuple[Tensor, Tensor]:
    """sum_k up(illumination_k) * factor_k + emission, with the factors accumulated at ``out_size`` (module
    docstring): the output (B, 3, Ho, Wo) and the new state (B, 3K + 4, Ho, Wo).

    Inputs at input size: K denoised illuminations and their demodulation factors (B, 3, H, W) each (SVGF: one;
    ReLAX: diffuse, specular), ``emission`` (None: none), ``color`` the sanitised input colour (kept on the
    background), ``hit`` (B, 1, H, W), ``valid`` the filter's reprojection confidence; ``previous`` the last
    state at output size (None, or another shape: start afresh). On surfaces the current factors are
    max(factor, eps) and the emission, on the background 0 and the colour seen, so a static view is exact.
    ``history_ok`` (B, 1, 1, 1) bool, the branch-free form: ``previous`` always has the state's shape and is
    used where ``history_ok``; elsewhere the result is the fresh start's. ``illumination_jitter``: where the
    illuminations' pixels sit (None: at this frame's samples, ``jitter``; zero: at the pixel centres).
    ``emission_hold``: on surfaces near a small emitter (at most ``HOLD_MAX_EMITTING`` emitting samples in the
    nearest sample's 3x3) the emission is held per output pixel (:func:`hold_emission`) instead of blended as
    the factors are; ``emission_hold_clamp`` false: without this frame's 3x3 min/max clamp (:func:`hold_emission`).
    ``history_mode``: how the history is read (:func:`read_history`). ``factor_energy_radius`` > 0: the light
    of the illumination times the accumulated factors is kept to that times this frame's factors over windows of
    that radius (:func:`keep_light`). ``presence``: per factor (B, 1, H, W), 1 where the sample has that factor's
    lobe (:func:`lobe_presence`; None: all): a factor is reconstructed and blended from the samples with its lobe,
    by the share of them (those without it weigh PRESENCE_FLOOR; the background counts as a factor 0 that every
    sample has).
    """
    zero = torch.zeros_like(color)
    cur = torch.cat([torch.where(hit > 0, f.clamp_min(eps), zero) for f in factors]
                    + [torch.where(hit > 0, zero if emission is None else emission, color)], 1)
    b, c, h, w = cur.shape
    wo, ho = out_size
    k = len(factors)
    if presence is None:
        now, weight, index = reconstruct_at_output(cur, out_size, jitter)
        share = None
    else:
        # a sample without the lobe weighs PRESENCE_FLOOR: where the samples with it are far from the output
        # pixel (their TAAU weight tiny), the pixel keeps the factors of the samples around it
        p_in = torch.cat([torch.where(hit > 0, p.to(cur.dtype), torch.ones_like(hit)) for p in presence], 1)
        p3 = torch.repeat_interleave(p_in + PRESENCE_FLOOR * (1 - p_in), 3, 1)
        both, weight, index = reconstruct_at_output(torch.cat([cur[:, :3 * k] * p3, p3, cur], 1), out_size, jitter)
        num, share, now = both[:, :3 * k], both[:, 3 * k:6 * k], both[:, 6 * k:]
        now = torch.cat([num / share, now[:, 3 * k:]], 1)  # share >= PRESENCE_FLOOR
    start, e = now, slice(c - 3, c)  # the fresh start; e: the emission (the colour seen on the background)
    if emission_hold:
        # small emitters only: a large light's rim keeps the blend's area average (held: one sample, aliased)
        lit = torch.where(hit > 0, (cur[:, e].amax(1, keepdim=True) > 0).to(cur.dtype), torch.zeros_like(hit))
        small = (_gather(box_sum(lit, 1), index, out_size) <= HOLD_MAX_EMITTING) & (_gather(hit, index, out_size) > 0)
        inside, sample = samples_inside(out_size, jitter, cur), _gather(cur[:, e], index, out_size)
        start = torch.cat([now[:, :c - 3], torch.where(small, lerp(now[:, e], sample, inside), now[:, e])], 1)
    if previous is None or (history_ok is None and tuple(previous.shape[1:]) != (c + 1, ho, wo)):
        acc, n = start, weight
    else:
        m = torch.zeros_like(cur[:, :2]) if motion is None else finite_motion(motion.to(cur.dtype))
        scale = size_ratio((wo, ho), (w, h), cur)
        warped, on = read_history(previous.to(cur.dtype), _gather(m, index, out_size), scale, history_mode)
        # surfaces follow the filter's reprojection; the background (camera motion only) always may
        keep = on * torch.where(_gather(hit, index, out_size) > 0, _gather(valid.to(cur.dtype), index, out_size),
                                torch.ones_like(weight))
        n = keep * warped[:, -1:].clamp(0, MAX_COUNT) + weight
        lo, hi = box_bounds(_ycocg(cur), 1, box_sigma, torch.ones_like(hit))
        lo, hi = _gather(lo, index, out_size), _gather(hi, index, out_size)
        if share is not None:  # the reconstruction of the samples with the lobe may lie outside their box
            y = _ycocg(now)
            lo, hi = torch.minimum(lo, y), torch.maximum(hi, y)
        prev = _rgb(torch.minimum(torch.maximum(_ycocg(warped[:, :-1]), lo), hi))
        a = torch.maximum(weight / n.clamp_min(1e-6), alpha * weight)
        if share is not None:  # a factor moves by the share of this frame's samples that have its lobe
            a = torch.cat([a * (share + (1 - share) * (1 - keep)), a.expand(-1, c - 3 * k, -1, -1)], 1)
        if emission_restart:  # where the emission changed, towards this frame's reconstruction (a fresh start's value)
            a_e = torch.maximum(a[:, -1:], emission_change(now[:, e], prev[:, e], _gather(hit, index, out_size)))
            a = torch.cat([a[:, :c - 3].expand(-1, c - 3, -1, -1), a_e.expand(-1, 3, -1, -1)], 1)
        acc = prev + a * (now - prev)
        if emission_hold:
            held = hold_emission(cur[:, e], hit, previous[:, e].to(cur.dtype), m, keep, start[:, e], sample, inside,
                                 index, out_size, scale, emission_hold_clamp, history_mode)
            acc = torch.cat([acc[:, :c - 3], torch.where(small, held, acc[:, e])], 1)
        if history_ok is not None:
            acc, n = select_history(history_ok, acc, start), select_history(history_ok, n, weight)
    at = jitter if illumination_jitter is None else illumination_jitter
    lit, lit_now = torch.zeros_like(acc[:, e]), torch.zeros_like(color)
    for j, illum in enumerate(illuminations):
        # background illumination is the colour seen: take the surface's neighbours' so a silhouette does not mix it in
        filled = torch.where(hit > 0, illum, box_mean(illum, 1, hit))
        lit = lit + to_output_size(filled, out_size, at) * acc[:, 3 * j: 3 * j + 3]
        if factor_energy_radius > 0:
            lit_now = lit_now + filled * cur[:, 3 * j: 3 * j + 3]
    if factor_energy_radius > 0:
        # the accumulated factors times an illumination filtered at input size are not the light of this frame's
        # factors times it where albedo and light vary together inside an input pixel (docs/DENOISERS.md "Energy
        # of the factors at output size": glass-of-water_x2 1.06 of the reference's light)
        lit = keep_light(lit, to_output_size(lit_now, out_size, at), _gather(hit, index, out_size),
                         factor_energy_radius)
    return (acc[:, e] + lit).clamp_min(0), torch.cat([acc, n], 1)


ENERGY_LIMIT = 1.25  # keep_light's ratio range [1 / limit, limit]: it restores lost or added light, it does not relight


def keep_light(x: Tensor, like: Tensor, hit: Tensor, radius: int) -> Tensor:
    """``x`` (B, 3, H, W) rescaled on surfaces (``hit``) so that its luminance summed over every window of
    :func:`window_mean` equals that of ``like``, what it should hold the light of (the ratio clamped to
    [1 / ENERGY_LIMIT, ENERGY_LIMIT]). Used for the remodulated light at output size (:func:`remodulate_at_output`)
    and by the affinity network for its temporal blend and a-trous output (models/affinity.py)."""
    m = hit.to(x.dtype)
    num = window_mean(luminance(like).clamp_min(0) * m, radius)
    den = window_mean(luminance(x).clamp_min(0) * m, radius)
    ratio = ((num + 1e-6) / (den + 1e-6)).clamp(1 / ENERGY_LIMIT, ENERGY_LIMIT)
    return torch.where(hit > 0, x * ratio, x)


def remodulate(filtered: list[Tensor], factors: list[Tensor], emission: Tensor | None, color: Tensor, hit: Tensor,
               eps: float, frame: Frame, params, previous: Tensor | None, confidence: Tensor,
               history_ok: Tensor | None = None, guide: Guide | None = None, prev: PrevGeometry | None = None,
               presence: list[Tensor] | None = None) -> tuple[Tensor, Tensor | None]:
    """The one way back from the filtered illumination to radiance at the output size, for every method.

    ``filtered``: the K denoised illuminations (B, 3, H, W) (SVGF: one; ReLAX: diffuse, specular) and
    ``factors`` their demodulation factors; ``emission`` (None: none) is added back, ``color`` (the sanitised
    input) kept on the background (``hit`` 0). ``previous``: the factors' last state (None: none), ``confidence``
    (B, 1, H, W) the filter's reprojection confidence; ``frame`` gives motion, jitter and the output size.
    With ``supersample_factors`` the factors are accumulated over frames: at output size when upscaling with
    ``factors_at_output`` (:func:`remodulate_at_output`), else at input size (:func:`supersample_factors`) and
    the remodulated colour goes through the jitter-aware bicubic. ``history_ok`` (B, 1, 1, 1) bool: the
    branch-free form (``previous`` always given; where not ok, the result equals the first frame's).
    ``guide`` and ``prev`` (this frame's and the previous frame's geometry): the per-surface read of the emission
    history of moving pixels (``emission_surface_motion``; without them every pixel is read as a static one).
    ``presence``: per factor (B, 1, H, W), where the sample has that factor's lobe (:func:`lobe_presence`), used
    with ``factor_presence`` (None: every sample has every lobe).

    Returns (radiance (B, 3, H_out, W_out), the factors' new state or None without ``supersample_factors``).
    """
    size = output_size(frame)
    supersample = bool(getattr(params, "supersample_factors", False))
    if not getattr(params, "factor_presence", False):
        presence = None
    jitter = frame.jitter
    if supersample and not getattr(params, "history_at_sample", True) and previous is not None and jitter is not None:
        # the histories are read at the pixel centres, so once they exist the filtered result stands for the
        # pixel centres, not for this frame's jittered samples: upsample it from there (a first frame: from the samples)
        jitter = jitter * 0 if history_ok is None else torch.where(history_ok.view(-1, 1), jitter * 0, jitter)
    if supersample and params.factors_at_output and upscales(color, size):
        return remodulate_at_output(filtered, factors, emission, color, hit, eps, previous, frame.motion, confidence,
                                   frame.jitter, size, params.factor_alpha, params.factor_box_sigma, history_ok,
                                   illumination_jitter=jitter,
                                   emission_hold=bool(getattr(params, "emission_sample_hold", False)),
                                   emission_hold_clamp=bool(getattr(params, "emission_hold_clamp", True)),
                                   history_mode=history_mode(params),
                                   emission_restart=bool(getattr(params, "emission_restart", False)),
                                   factor_energy_radius=int(getattr(params, "factor_energy_radius", 0)),
                                   presence=presence)
    state = None
    if supersample:
        current = torch.cat(list(factors) + ([] if emission is None else [emission]), 1)
        if history_ok is not None:  # no history: this frame's factors with a count of 1, as previous=None gives
            previous = select_history(history_ok, previous.to(current.dtype), fresh_state(current))
            confidence = select_history(history_ok, confidence, torch.zeros_like(confidence))
        em = None
        if emission is not None:
            read = None
            if guide is not None and prev is not None and previous is not None:
                m = torch.zeros_like(current[:, :2]) if frame.motion is None else finite_motion(frame.motion.to(current))
                read = surface_read(guide, prev, m, params)
            em = EmissionHistory(params.emission_minmax_box, params.emission_surface_motion, read)
        accumulated, state = supersample_factors(current, previous, frame.motion, confidence, hit, params.factor_alpha,
                                                 params.factor_box_sigma, em, history_mode(params),
                                                 None if presence is None else
                                                 [torch.where(hit > 0, p, torch.ones_like(p)) for p in presence])
        split = accumulated.split(3, 1)
        factors, emission = split[:len(factors)], (None if emission is None else split[len(factors)])
    out = filtered[0] * factors[0].clamp_min(eps)
    for illumination, factor in zip(filtered[1:], factors[1:]):
        out = out + illumination * factor.clamp_min(eps)
    if emission is not None:
        out = out + emission
    out = torch.where(hit > 0, out, color)
    return to_output_size(out, size, jitter), state
