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
from torch import Tensor

from rtdenoise.camera import project
from rtdenoise.frame import Frame

from ..common.color import lerp, luminance
from ..common.reproject import PrevGeometry, ReprojectConfig, history_coords, previous_coords, reproject
from .demodulate import Signals
from .pack import CHANNELS, fast, history, moments, pack, slow


def dominant_factor(n_dot_v: Tensor, roughness: Tensor) -> Tensor:
    """GGX dominant-direction factor f = saturate((1 - NoV)^10.8649 (1 - a) + a), a = 0.298475 ln(39.4115 -
    39.0029 r) (NRD GetSpecularDominantFactor): 1 for a mirror, ~0 for a rough lobe."""
    a = 0.298475 * torch.log(39.4115 - 39.0029 * roughness.clamp(0, 1))
    return ((1 - n_dot_v.clamp(0, 1)) ** 10.8649 * (1 - a) + a).clamp(0, 1)


def virtual_coords(s: Signals, frame: Frame, prev: PrevGeometry, hitdist: Tensor, surface: Tensor) -> Tensor:
    """Previous-buffer coordinates of the virtual point X + normalize(X - camera) * hit_distance.

    The camera-induced part comes from projecting the virtual point with the previous camera; the reflector's own
    motion comes from the motion vectors: coords = surface coords + (proj_prev(X_virtual) - proj_prev(X)). For a
    static reflector this is exactly the projected virtual point; a moving mirror carries its reflection with it
    (format v1 has no 3D motion, so NRD's world-space form is not available). A missing hit (0: the reflection
    ray escaped) is the environment at 1000 units. Curvature (NRD's thin-lens hit' = hit / (2 C hit + 1)) is not
    modelled: the reflector is treated as flat.
    """
    g = s.guide
    cam = frame.camera.to_world[:, :3, 3].to(g.position.dtype).view(-1, 3, 1, 1)
    view = g.position - cam
    view = view / view.norm(dim=1, keepdim=True).clamp_min(1e-8)
    d = torch.where(hitdist > 0, hitdist, torch.full_like(hitdist, 1e3))
    xv = g.position + view * d
    h, w = g.depth.shape[-2:]
    both = torch.cat([xv, g.position], 0).double()
    tw = prev.camera.to_world.repeat(2, 1, 1)
    fov = prev.camera.fov_x.repeat(2)
    pix, _ = project(both, tw, fov, (w, h))
    pv, ps = pix.to(g.depth.dtype).chunk(2, 0)
    return surface + (pv - ps)


def accumulate(current: Tensor, hist: Tensor, conf: Tensor, max_frames: int, fast_frames: int) -> Tensor:
    """Slow = lerp(hist, cur, 1 / h), h = min(h + 1, max) (1 after a reset); fast the same capped at fast_frames;
    moments (L, L^2) at the fast rate. Returns the packed (slow 3, fast 3, moments 2, h 1)."""
    one = torch.ones_like(conf)
    h = conf * torch.clamp(history(hist).clamp_min(0) + 1, max=float(max_frames)) + (1 - conf) * one
    a = 1 / h
    a_fast = torch.maximum(a, one / fast_frames)
    lum = luminance(current)
    slow_colour = lerp(slow(hist), current, a)
    fast_colour = lerp(fast(hist), current, a_fast)
    m = lerp(moments(hist), torch.cat([lum, lum * lum], 1), a_fast)
    return pack(slow_colour, fast_colour, m, h)


def fresh(current: Tensor) -> Tensor:
    """The packed history of a pixel seen for the first time."""
    lum = luminance(current)
    return pack(current, current, torch.cat([lum, lum * lum], 1), torch.ones_like(lum))


def temporal(frame: Frame, s: Signals, diffuse: Tensor, specular: Tensor | None, state, params
             ) -> tuple[Tensor, Tensor | None]:
    """Accumulate both signals; returns their packed histories (B, 9, H, W) (specular None when absent)."""
    if state is None:  # single frame / first frame: no temporal work
        return fresh(diffuse), None if specular is None else fresh(specular)
    dtype = s.compute_dtype
    cfg = ReprojectConfig(params.depth_tolerance, params.normal_tolerance, params.temperature, False,
                          params.fallback_3x3)
    motion = frame.motion if frame.motion is not None else torch.zeros_like(s.color[:, :2])
    coords = previous_coords(motion, frame.jitter, state.prev.jitter).to(dtype)
    at = None if params.history_at_sample else history_coords(motion).to(dtype)
    packs = [state.diffuse.to(dtype)] + ([state.specular.to(dtype)] if specular is not None and
                                       state.specular is not None else [])
    hist, conf = reproject(coords, s.guide, state.prev, torch.cat(packs, 1), cfg, at)
    d = accumulate(diffuse, hist[:, :CHANNELS], conf, params.max_accumulated_frames_diffuse, params.fast_history_frames)
    if specular is None:
        return d, None
    if state.specular is None:
        return d, fresh(specular)
    sh, sc = hist[:, CHANNELS:2 * CHANNELS], conf
    if params.virtual_motion and frame.camera is not None and state.prev.camera is not None:
        vcoords = virtual_coords(s, frame, state.prev, s.specular_hitdist if s.specular_hitdist is not None
                                 else torch.zeros_like(s.guide.depth), coords)
        vat = None if at is None else at + (vcoords - coords)  # the history moves with the virtual point too
        vh, vc = reproject(vcoords, s.guide, state.prev, state.specular.to(dtype), cfg, vat)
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
    sp = accumulate(specular, sh, sc, params.max_accumulated_frames_specular, params.fast_history_frames)
    return d, sp
