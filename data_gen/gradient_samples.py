"""A-SVGF's forward-projected gradient samples (Schied et al. 2018, sec. 4; Q2RTX ``asvgf_fwd_project``).

Per 3x3 stratum of frame t-1, the hit pixel brightest in t-1's colour (Q2RTX's pick) gives one surface point X.
X moves with its object, X' = M(t) M(t-1)^-1 X, and is projected with frame t's camera; where X' is on screen and
the first hit of the ray from camera t through it is X' (same object, same point), it is shaded again in the scene
state of t from camera t, with t-1's random numbers: the independent sampler's stream of a sample is
tea(seed, index) (Mitsuba's ``independent::seed``), so :func:`replay_sampler` rebuilds the streams of that pixel's
``spp`` samples exactly (index pixel * spp + s, seed ``frame_seed(t - 1)``). The gradient new - old is then the
change of shading of one surface point seen from the current camera: motion is reprojection's job, not the
gradient's. At most one sample per stratum of frame t (Q2RTX: one per stratum, the others dropped); a collision
keeps the brightest.

Output: format v1's ``gradient_samples`` (new, old, valid) at the landing pixel of each kept sample, 0 elsewhere:
new = Rec. 709 luminance of the re-shaded sample, old = that of t-1's colour at the source pixel.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import drjit as dr
import mitsuba as mi
import numpy as np

from rtdenoise.camera import halton_jitter

from .gbuffer import CameraState, aligned, gbuffer, make_rays, pixel_grid, primary_hits
from .integrator import trace
from .motion import project_points

STRATUM = 3
LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709, as denoise/common/color.py
VISIBLE_REL_TOL = 1e-3  # |first hit - X'| / |X' - camera|: the same surface point (float32 positions: ~1e-6)


@functools.cache
def _replay_sampler_type() -> type:
    """The class is made once a Mitsuba variant is set (``DRJIT_STRUCT`` names the variant's PCG32)."""

    class ReplaySampler:
        DRJIT_STRUCT = {"rng": mi.PCG32}  # lets drjit's loops carry the generator's state

        def __init__(self, rng=None):
            self.rng = mi.PCG32() if rng is None else rng

        def next_1d(self, active=True) -> mi.Float:
            return self.rng.next_float32()

        def next_2d(self, active=True) -> mi.Point2f:
            u = self.rng.next_float32()
            return mi.Point2f(u, self.rng.next_float32())

    return ReplaySampler


def replay_sampler(seed: int, index: np.ndarray):
    """The random streams of chosen lanes of ``mi.load_dict({"type": "independent"}).seed(seed, n)``: lane k gets
    the stream of sample index ``index[k]`` (PCG32 seeded with tea(seed, index), Mitsuba's independent sampler),
    whatever the wavefront size. It duck-types the two calls the tracer makes (next_1d, next_2d)."""
    # an opaque seed: a literal would be compiled into the kernel, one kernel per frame
    v0, v1 = mi.sample_tea_32(dr.opaque(mi.UInt32, seed), mi.UInt32(aligned(index, np.uint32)))
    rng = mi.PCG32(len(index))
    rng.seed(v0, v1)
    return _replay_sampler_type()(rng)


@dataclass
class PreviousFrame:
    """What the forward projection reads of frame t-1 (pixels row-major): colour (3, N), position (3, N), object
    id (N,) int (0 = background). A real-time renderer has these buffers; the render loop reads them from t-1's
    file, or :func:`previous_frame` renders them (the same values: the render is deterministic)."""

    color: np.ndarray
    position: np.ndarray
    object_id: np.ndarray

    @staticmethod
    def of_channels(ch: dict[str, np.ndarray]) -> "PreviousFrame":
        """From (C, H, W) channels as written or read (``color``, ``position``, ``object_id``)."""
        flat = {k: np.asarray(ch[k], np.float32).reshape(ch[k].shape[0], -1) for k in ("color", "position", "object_id")}
        return PreviousFrame(flat["color"], flat["position"], flat["object_id"][0].astype(np.int64))


def previous_frame(ctx_prev, cam_prev: CameraState, size: tuple[int, int], t_prev: int, st) -> PreviousFrame:
    """Frame ``t_prev``'s colour and primary hits, rendered as render_frame renders them."""
    from .render import render_noisy

    x, y = pixel_grid(size, halton_jitter(t_prev))
    g = gbuffer(ctx_prev.scene, make_rays(cam_prev, size, x, y), cam_prev, ctx_prev.ids, ctx_prev.materials)
    color = render_noisy(ctx_prev, cam_prev, size, halton_jitter(t_prev), st.spp, st.frame_seed(t_prev), st.tracer)["color"]
    return PreviousFrame(color, g.position, g.object_id.astype(np.int64))


def _first_per_group(group: np.ndarray, priority: np.ndarray) -> np.ndarray:
    """Indices (into the arrays) of the element with the highest priority in each group (ties: lowest index)."""
    order = np.lexsort((np.arange(len(group)), -priority, group))
    _, first = np.unique(group[order], return_index=True)
    return order[first]


def _strata_of(px: np.ndarray, py: np.ndarray, w: int) -> np.ndarray:
    return (py // STRATUM) * (-(-w // STRATUM)) + px // STRATUM


def brightest_per_stratum(lum: np.ndarray, hit: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Flat pixel indices of the brightest hit pixel of each 3x3 stratum that has one (ties: the first in row-major
    order within the stratum)."""
    w, h = size
    h3, w3 = -(-h // STRATUM), -(-w // STRATUM)
    score = np.full((h3 * STRATUM, w3 * STRATUM), -np.inf)
    score[:h, :w] = np.where(hit, lum, -np.inf).reshape(h, w)
    blocks = score.reshape(h3, STRATUM, w3, STRATUM).transpose(0, 2, 1, 3).reshape(h3, w3, STRATUM * STRATUM)
    k = blocks.argmax(-1)
    ys = np.arange(h3)[:, None] * STRATUM + k // STRATUM
    xs = np.arange(w3)[None, :] * STRATUM + k % STRATUM
    found = np.isfinite(np.take_along_axis(blocks, k[..., None], -1)[..., 0])
    return (ys * w + xs)[found]


def gradient_samples(ctx, cam: CameraState, size: tuple[int, int], prev: PreviousFrame, relative, seed_prev: int,
                     spp: int, params) -> np.ndarray:
    """(3, N) float32: (new, old, valid) of the forward-projected samples at their landing pixels.

    ``ctx``: frame t's FrameContext; ``cam``: frame t's camera; ``relative(object_id)``: M(t) M(t-1)^-1 of that
    object; ``seed_prev``: frame t-1's sampler seed.
    """
    w, h = size
    n_px = w * h
    out = np.zeros((3, n_px), np.float32)
    lum_prev = np.nan_to_num(LUMA @ prev.color.astype(np.float64), nan=0.0, posinf=0.0, neginf=0.0)
    src = brightest_per_stratum(lum_prev, prev.object_id > 0, size)  # a background pixel has no surface to move
    if len(src) == 0:
        return out
    x_prev = prev.position[:, src].astype(np.float64)
    oid = prev.object_id[src]
    x_now = np.empty_like(x_prev)
    for k in np.unique(oid):
        m = relative(int(k))
        sel = oid == k
        x_now[:, sel] = m[:3, :3] @ x_prev[:, sel] + m[:3, 3:4]
    q = project_points(x_now, cam, size)
    on = np.isfinite(q).all(0) & (q[0] >= 0) & (q[0] < w) & (q[1] >= 0) & (q[1] < h)
    src, x_now, oid, q = src[on], x_now[:, on], oid[on], q[:, on]
    if len(src) == 0:
        return out
    # visibility at t: the first hit of camera t's ray through X' is X' itself (Q2RTX compares visibility ids)
    hit, p_hit, _, _, hit_oid, _ = primary_hits(ctx.scene, make_rays(cam, size, q[0], q[1]), ctx.ids)
    dist = np.linalg.norm(x_now - cam.to_world[:3, 3:4], axis=0)
    seen = hit & (hit_oid == oid) & (np.linalg.norm(p_hit - x_now, axis=0) <= VISIBLE_REL_TOL * dist)
    src, q = src[seen], q[:, seen]
    if len(src) == 0:
        return out
    land = np.floor(q[1]).astype(np.int64) * w + np.floor(q[0]).astype(np.int64)
    keep = _first_per_group(_strata_of(land % w, land // w, w), lum_prev[src])
    src, q, land = src[keep], q[:, keep], land[keep]
    # t-1's streams of these pixels' spp samples, through X' from camera t, in the scene state of t
    lanes = (src[:, None] * spp + np.arange(spp)).ravel()
    r = trace(ctx.scene, replay_sampler(seed_prev, lanes),
              make_rays(cam, size, np.repeat(q[0], spp), np.repeat(q[1], spp)), params)
    color = r.diffuse + r.specular + r.emission
    dr.eval(color)
    new = LUMA @ np.array(color, dtype=np.float64).reshape(3, len(src), spp).mean(-1)
    out[0, land] = np.nan_to_num(new, nan=0.0, posinf=0.0, neginf=0.0)
    out[1, land] = lum_prev[src]
    out[2, land] = 1.0
    return out
