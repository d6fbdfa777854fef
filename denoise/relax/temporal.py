"""ReLAX pass 2 (NRD RELAX_TemporalAccumulation): slow + fast histories and moments, per signal.

Diffuse reprojects with surface motion. Specular blends surface motion with *virtual* motion (the reflected
image moves like a point hit_distance behind the surface, seen through it), by the GGX dominant-direction factor
of its roughness: mirrors follow the virtual motion, rough lobes the surface (NRD).

Deviation from NRD, because format v1 carries 2D motion only: disocclusion uses the SVGF depth/normal tests of
:mod:`..common.reproject` (depth compared in the previous camera) instead of NRD's plane distance between
world positions, which needs 3D object motion and would reject every moving object.

The histories are read at the pixel centre + motion, the geometry at the jittered sample (NRD reads history from
the unjittered pixel centre; denoise/common/reproject.py), unless ``history_at_sample``.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor

from rtdenoise.camera import project
from rtdenoise.frame import Frame

from ..common.color import lerp, luminance
from ..common.reproject import PrevGeometry, ReprojectConfig, history_coords, previous_coords, reproject
from ..common.taps import Padded
from .demodulate import Signals
from .pack import CHANNELS, fast, history, loaded, moments, pack, slow


ENVIRONMENT_DISTANCE = 1e3  # the hit distance of a reflection ray that escaped (0 in format v1)
MAX_VIRTUAL_MOTION_ACCELERATION = 15.0  # NRD Common.hlsli NRD_MAX_ALLOWED_VIRTUAL_MOTION_ACCELERATION


def dominant_factor(n_dot_v: Tensor, roughness: Tensor) -> Tensor:
    """GGX dominant-direction factor f = saturate((1 - NoV)^10.8649 (1 - a) + a), a = 0.298475 ln(39.4115 -
    39.0029 r) (NRD GetSpecularDominantFactor): 1 for a mirror, ~0 for a rough lobe."""
    a = 0.298475 * torch.log(39.4115 - 39.0029 * roughness.clamp(0, 1))
    return ((1 - n_dot_v.clamp(0, 1)) ** 10.8649 * (1 - a) + a).clamp(0, 1)


def virtual_coords(s: Signals, frame: Frame, prev: PrevGeometry, hitdist: Tensor, surface: Tensor, params
                   ) -> Tensor:
    """Previous-buffer coordinates of the virtual point X + normalize(X - camera) * hit_distance.

    The camera-induced part comes from projecting the virtual point with the previous camera; the reflector's own
    motion comes from the motion vectors: coords = surface coords + (proj_prev(X_virtual) - proj_prev(X)). For a
    static reflector this is exactly the projected virtual point; a moving mirror carries its reflection with it
    (format v1 has no 3D motion, so NRD's world-space form is not available). A missing hit (0: the reflection
    ray escaped) is the environment at 1000 units. The hit distance is the 3x3 minimum
    (``virtual_hitdist_min_3x3``) focused through the reflector's curvature (``virtual_curvature``, NRD's thin
    lens hit / (2 C hit + 1)); where the focused point would move more than 15x the surface's own motion (NRD
    NRD_MAX_ALLOWED_VIRTUAL_MOTION_ACCELERATION) the reflector is taken as flat.
    """
    g = s.guide
    cam = frame.camera.to_world[:, :3, 3].to(g.position.dtype).view(-1, 3, 1, 1)
    view = g.position - cam
    view = view / view.norm(dim=1, keepdim=True).clamp_min(1e-8)
    d = torch.where(hitdist > 0, hitdist, torch.full_like(hitdist, ENVIRONMENT_DISTANCE))
    if params.virtual_hitdist_min_3x3:
        d = min_hit_distance_3x3(d, g.hit)
    points = [g.position, g.position + view * d]
    motion = frame.motion if frame.motion is not None else torch.zeros_like(surface)
    if params.virtual_curvature:
        c = curvature_along_motion(g, cam, motion)
        points.append(g.position + view * thin_lens(d, c))
    h, w = g.depth.shape[-2:]
    n = len(points)
    pix, _ = project(torch.cat(points, 0).double(), prev.camera.to_world.repeat(n, 1, 1),
                     prev.camera.fov_x.repeat(n), (w, h))
    pix = pix.to(g.depth.dtype).chunk(n, 0)
    shift = pix[1] - pix[0]
    if params.virtual_curvature:
        focused = pix[2] - pix[0]
        parallax = motion.norm(dim=1, keepdim=True)
        ok = focused.norm(dim=1, keepdim=True) < MAX_VIRTUAL_MOTION_ACCELERATION * parallax + 1.0 / w
        shift = torch.where(ok, focused, shift)
    return surface + shift


def min_hit_distance_3x3(hitdist: Tensor, hit: Tensor) -> Tensor:
    """The smallest hit distance over the 3x3 neighbourhood's surface pixels (NRD minHitDist3x3): the closest
    reflected object decides the virtual motion of a pixel whose own sample hit something farther."""
    far = torch.where(hit > 0, hitdist, torch.full_like(hitdist, float("inf")))
    m = -F.max_pool2d(-far, 3, 1, 1)
    return torch.where(torch.isfinite(m), m, hitdist)


def thin_lens(hitdist: Tensor, curvature: Tensor) -> Tensor:
    """The virtual image distance of an object hit_distance away seen in a reflector of curvature C (1 / radius,
    convex > 0): hit / (2 C hit + 1) (NRD ApplyThinLensEquation)."""
    den = 2 * curvature * hitdist + 1
    den = torch.where(den.abs() < 1e-6, torch.full_like(den, 1e-6), den)
    return hitdist / den


def curvature_along_motion(g, cam: Tensor, motion: Tensor) -> Tensor:
    """Curvature C = (n - N) . (x - X) / |x - X|^2 (B, 1, H, W) toward the right and lower neighbours, mixed by
    the motion's direction (NRD RELAX_TemporalAccumulation): x is where the neighbour's camera ray meets this
    pixel's tangent plane, n the neighbour's normal; a sphere of radius R gives 1 / R, a plane 0. Background
    neighbours do not count; if the camera is inside a concave reflector (|X - camera| < -1 / C) C is scaled by
    N.V (NRD's correction #1). NRD's high-parallax variant (an edge as long as the motion) is not modelled."""
    x_p, n_p = g.position, g.normal
    to_p = x_p - cam
    ray_p = (to_p * n_p).sum(1, keepdim=True)
    pos, nrm, hit = Padded(x_p, 1), Padded(n_p, 1), Padded(g.hit, 1)
    xs, ns, ws = [], [], []
    for (dx, dy), m in (((1, 0), motion[:, 0:1]), ((0, 1), motion[:, 1:2])):
        v = pos.tap(dx, dy) - cam
        v = v / v.norm(dim=1, keepdim=True).clamp_min(1e-8)
        cos_v = (v * n_p).sum(1, keepdim=True)
        cos_v = torch.where(cos_v.abs() < 1e-4, torch.full_like(cos_v, 1e-4), cos_v)
        xs.append(cam + v * (ray_p / cos_v))  # line-plane intersection
        ns.append(nrm.tap(dx, dy))
        ws.append((m.abs() + 1.0 / 256) * hit.tap(dx, dy) * g.hit)
    total = (ws[0] + ws[1]).clamp_min(1e-12)
    x = (xs[0] * ws[0] + xs[1] * ws[1]) / total
    n = ns[0] * ws[0] + ns[1] * ws[1]
    n = n / n.norm(dim=1, keepdim=True).clamp_min(1e-8)
    edge = x - x_p
    c = ((n - n_p) * edge).sum(1, keepdim=True) / (edge * edge).sum(1, keepdim=True).clamp_min(1e-12)
    c = torch.where((ws[0] + ws[1]) > 0, c, torch.zeros_like(c))
    view = -to_p / to_p.norm(dim=1, keepdim=True).clamp_min(1e-8)
    n_dot_v = (view * n_p).sum(1, keepdim=True).clamp(0, 1)
    inside = to_p.norm(dim=1, keepdim=True) * (-c) > 1
    return torch.where(inside, c * n_dot_v, c)


def accumulate(current: Tensor, hist: Tensor, conf: Tensor, max_frames: int, fast_frames: int,
               moments_at_slow_rate: bool = True, confidence: Tensor | None = None) -> Tensor:
    """Slow = lerp(hist, cur, 1 / h), h = min(h + 1, max) (1 after a reset); fast the same capped at fast_frames;
    moments (L, L^2) at the slow rate (NRD keeps the 2nd moment in the slow history) or the fast one. Returns the
    packed (slow 3, fast 3, moments 2, h 1). ``confidence`` (B, 1, H, W) in [0, 1] (None: 1): NRD's history
    confidence, both caps scaled by it (never below 1 frame): 0 takes this frame's input alone."""
    one = torch.ones_like(conf)
    cap, cap_fast = float(max_frames), float(fast_frames)
    if confidence is not None:
        cap = (confidence * max_frames).clamp_min(1.0)
        cap_fast = (confidence * fast_frames).clamp_min(1.0)
    h = conf * torch.clamp(history(hist).clamp_min(0) + 1, max=cap) + (1 - conf) * one
    a = 1 / h
    a_fast = torch.maximum(a, one / cap_fast)
    lum = luminance(current)
    slow_colour = lerp(slow(hist), current, a)
    fast_colour = lerp(fast(hist), current, a_fast)
    m = lerp(moments(hist), torch.cat([lum, lum * lum], 1), a if moments_at_slow_rate else a_fast)
    return pack(slow_colour, fast_colour, m, h)


def fresh(current: Tensor) -> Tensor:
    """The packed history of a pixel seen for the first time."""
    lum = luminance(current)
    return pack(current, current, torch.cat([lum, lum * lum], 1), torch.ones_like(lum))


def reproject_histories(frame: Frame, s: Signals, state, params
                        ) -> tuple[Tensor, Tensor, Tensor | None, Tensor | None]:
    """The previous packed histories read at this frame's pixels: (diffuse (B, 9, H, W), its confidence
    (B, 1, H, W), specular, its confidence); the specular pair None when this frame or the state has none."""
    dtype = s.compute_dtype
    cfg = ReprojectConfig(params.depth_tolerance, params.normal_tolerance, params.temperature, False,
                          params.fallback_3x3)
    motion = frame.motion if frame.motion is not None else torch.zeros_like(s.color[:, :2])
    coords = previous_coords(motion, frame.jitter, state.prev.jitter).to(dtype)
    at = None if params.history_at_sample else history_coords(motion).to(dtype)
    with_specular = s.specular is not None and state.specular is not None
    packs = [loaded(state.diffuse.to(dtype))] + ([loaded(state.specular.to(dtype))] if with_specular else [])
    hist, conf = reproject(coords, s.guide, state.prev, torch.cat(packs, 1), cfg, at)
    if not with_specular:
        return hist[:, :CHANNELS], conf, None, None
    sh, sc = hist[:, CHANNELS:2 * CHANNELS], conf
    if params.virtual_motion and frame.camera is not None and state.prev.camera is not None:
        vcoords = virtual_coords(s, frame, state.prev, s.specular_hitdist if s.specular_hitdist is not None
                                 else torch.zeros_like(s.guide.depth), coords, params)
        vat = None if at is None else at + (vcoords - coords)  # the history moves with the virtual point too
        vh, vc = reproject(vcoords, s.guide, state.prev, loaded(state.specular.to(dtype)), cfg, vat)
        cam = frame.camera.to_world[:, :3, 3].to(dtype).view(-1, 3, 1, 1)
        v = cam - s.guide.position
        v = v / v.norm(dim=1, keepdim=True).clamp_min(1e-8)
        nov = (v * s.guide.normal).sum(1, keepdim=True)
        rough = s.guide.roughness if s.guide.roughness is not None else torch.ones_like(nov)
        wv = dominant_factor(nov, rough) * vc
        # (wv virt + (1 - wv) conf_s surf) / (...): an invalid virtual tap falls back to the surface history
        ws = (1 - wv) * sc
        tot = wv + ws
        sh = (wv * vh + ws * sh) / tot.clamp_min(1e-6)
        sc = tot.clamp(0, 1)
    return hist[:, :CHANNELS], conf, sh, sc


def temporal(diffuse: Tensor, specular: Tensor | None, histories, params, confidence: Tensor | None = None
             ) -> tuple[Tensor, Tensor | None]:
    """Accumulate both signals into their reprojected ``histories`` (:func:`reproject_histories`; None on a first
    frame: no temporal work); returns the packed histories (B, 9, H, W) (specular None when absent).
    ``confidence``: the history confidence of both signals (:func:`accumulate`; None: full)."""
    if histories is None:
        return fresh(diffuse), None if specular is None else fresh(specular)
    dh, dc, sh, sc = histories
    d = accumulate(diffuse, dh, dc, params.max_accumulated_frames_diffuse, params.fast_history_frames,
                   params.moments_at_slow_rate, confidence)
    if specular is None:
        return d, None
    if sh is None:
        return d, fresh(specular)
    return d, accumulate(specular, sh, sc, params.max_accumulated_frames_specular, params.fast_history_frames,
                         params.moments_at_slow_rate, confidence)
