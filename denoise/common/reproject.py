"""Backward reprojection of history with SVGF's validity tests (Falcor SVGFReproject), shared by every method.

Two places to read (docs/DENOISERS.md, "Conventions every method shares"):

- the previous frame's *geometry* (depth, normal, hit) was rendered with its own jitter, so the buffer index of
  this pixel's sample in the previous frame is (pixel_centre + jitter_t + motion) - 0.5 - jitter_{t-1}
  (:func:`previous_coords`; ignoring both jitters misaligned world positions by 0.01-0.03 units at 128x128);
- the *history* (colour, moments, history length) is an average over the jittered samples of a pixel, so it stands
  for the pixel's area, centred on the pixel: it is read at pixel_centre + motion - 0.5 (:func:`history_coords`),
  the convention of Falcor (``floor(pos) + motion``), NRD and Q2RTX. A static view then reads each history pixel
  in place; read at the jittered offset it would be bilinearly resampled by jitter_t - jitter_{t-1} (0.25-0.6 px
  with Halton(2, 3)) every frame, and the accumulated blur grows.

With both, the geometry tests at the jittered coordinates decide whether this surface was seen, and each history
tap is also tested against the geometry stored at that tap (Falcor's form), so a history read across a silhouette
takes only the taps of this surface; the confidence is the product of the two.

Validity of one bilinear tap (Falcor `isReprjValid`): on screen, both pixels hit geometry,
|z_prev - z| / (fwidth(z) + 0.01) < depth_tolerance (10) and |n - n_prev| / (fwidth(n) + 0.01) < normal_tolerance
(16), optionally the same object id (paper). z is this pixel's surface seen from the *previous* camera when the
cameras are known, so a camera moving along its axis does not fail every test. Each test has a soft form,
sigmoid((tolerance - ratio) / temperature), that tuning can differentiate; temperature 0 is the hard test.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import torch
from torch import Tensor

from rtdenoise.camera import pixel_centres, project
from rtdenoise.frame import Camera
from rtdenoise.resample import finite_motion

from .gbuffer import Guide
from .state import Slot, carried, history_ok, parts


def _camera(t: dict[str, Tensor]) -> Camera:
    return Camera(t["to_world"], t["fov_x"], torch.zeros_like(t["fov_x"]), torch.zeros_like(t["fov_x"]))


@dataclass
class PrevGeometry:
    """What reprojection needs of the previous frame (kept in every method's state)."""

    depth: Tensor = carried(("B", 1, "H", "W"), "last frame's sanitised depth (0 on background): the reprojection "
                                                "depth test")
    normal: Tensor = carried(("B", 3, "H", "W"), "last frame's sanitised normal (0 on background)")
    hit: Tensor = carried(("B", 1, "H", "W"), "1 where last frame's pixel hit a surface with finite G-buffers")
    jitter: Tensor = carried(("B", 2), "last frame's jitter (input pixels)", dtype="float32")
    camera: Camera | None = parts(
        {"camera_to_world": ("to_world", Slot(("B", 4, 4), "last frame's camera-to-world (Mitsuba convention)",
                                              "float64")),
         "fov_x": ("fov_x", Slot(("B",), "last frame's horizontal field of view, degrees", "float64"))}, _camera)
    object_id: Tensor | None = None  # not in the ONNX graphs (use_object_id is not exported)
    position: Tensor | None = None

    def trusted(self, camera: Camera, ok: Tensor) -> "PrevGeometry":
        """The branch-free form's guard: where the history is not valid (``ok`` (B, 1, 1, 1) False) the previous
        camera is the current one, so reprojection never inverts an engine's zero-filled matrix (the temporal
        result is discarded there anyway)."""
        okc = ok.reshape(-1, 1, 1)
        okf = ok.reshape(-1)
        cam = Camera(torch.where(okc, self.camera.to_world, camera.to_world),
                     torch.where(okf, self.camera.fov_x, camera.fov_x), camera.near, camera.far)
        return dataclasses.replace(self, camera=cam)

    @staticmethod
    def of(guide: Guide, jitter: Tensor | None, camera: Camera | None, store) -> "PrevGeometry":
        b = guide.depth.shape[0]
        j = torch.zeros(b, 2, dtype=torch.float32) if jitter is None else jitter.to(torch.float32)
        return PrevGeometry(store(guide.depth), store(guide.normal), store(guide.hit), j.detach(), camera,
                            None if guide.object_id is None else store(guide.object_id),
                            None if guide.position is None else store(guide.position))


def guard_history(state, frame, branch_free: bool):
    """(state, history_ok) for a step: ``history_ok`` None on the torch path; in the branch-free form
    ``state.valid > 0.5`` (B, 1, 1, 1) bool, and the state's previous camera trusted only there."""
    if not branch_free:
        return state, None
    ok = history_ok(state)
    return dataclasses.replace(state, prev=state.prev.trusted(frame.camera, ok)), ok


@dataclass
class ReprojectConfig:
    depth_tolerance: Tensor | float = 10.0
    normal_tolerance: Tensor | float = 16.0
    temperature: float = 0.0  # 0: hard tests; > 0: sigmoid with this width (in tolerance-ratio units)
    use_object_id: bool = False
    fallback_3x3: bool = True
    min_weight: float = 0.01  # Falcor: the valid bilinear weights must sum to >= 0.01


def soft_step(x: Tensor, temperature: float) -> Tensor:
    """1 where x > 0: hard (temperature 0) or sigmoid(x / temperature), the differentiable form for tuning."""
    if temperature <= 0:
        return (x > 0).to(x.dtype)
    return torch.sigmoid(x / temperature)


def previous_coords(frame_motion: Tensor, jitter: Tensor | None, prev_jitter: Tensor | None) -> Tensor:
    """Buffer-index coordinates (B, 2, H, W) in the previous frame: centre + jitter_t + motion - 0.5 - jitter_{t-1}.

    Non-finite motion vectors are sent far off screen (:func:`rtdenoise.resample.finite_motion`), so that pixel
    simply has no history.
    """
    h, w = frame_motion.shape[-2:]
    motion = finite_motion(frame_motion.float())
    pc = pixel_centres((w, h), None if jitter is None else jitter.float())
    pj = torch.zeros(1, 2, 1, 1) if prev_jitter is None else prev_jitter.float().view(-1, 2, 1, 1)
    return pc + motion - 0.5 - pj


def history_coords(frame_motion: Tensor) -> Tensor:
    """Buffer-index coordinates (B, 2, H, W) of a pixel's history in the previous frame: centre + motion - 0.5
    (no jitter: the history stands for the pixel's area). Non-finite motion goes off screen, as above."""
    return previous_coords(frame_motion, None, None)


def reference_depth(guide: Guide, prev: PrevGeometry) -> Tensor:
    """Depth this pixel's surface had in the previous camera (or the current depth without cameras/positions)."""
    if prev.camera is None or guide.position is None:
        return guide.depth
    h, w = guide.depth.shape[-2:]
    _, z = project(guide.position.double(), prev.camera.to_world, prev.camera.fov_x, (w, h))
    return torch.where(guide.hit > 0, z.to(guide.depth.dtype), guide.depth)


def vector_length(v: Tensor) -> Tensor:
    """Euclidean length over the 3 channels of ``v`` (B, 3, H, W) -> (B, 1, H, W), written out: ``norm(dim=1)``
    of a (B, 3, H, W) tensor is a strided reduction that took 160 ms at 1280x720 on one CPU thread (this: 5 ms).
    The floor keeps the gradient at v = 0 finite (0, as norm's), and moves the length there by 1e-15 at most."""
    x, y, z = v[:, 0:1], v[:, 1:2], v[:, 2:3]
    return torch.sqrt((x * x + y * y + z * z).clamp_min(1e-30))


def _gather(x: Tensor, idx: Tensor) -> Tensor:
    """x (B, C, H, W) read at flat indices idx (B, 1, H, W) -> (B, C, H, W)."""
    b, c, h, w = x.shape
    return x.reshape(b, c, h * w).gather(2, idx.reshape(b, 1, -1).expand(b, c, -1)).reshape(b, c, *idx.shape[-2:])


class _Taps:
    """Reads the previous geometry and history at integer buffer positions (x, y), with validity."""

    def __init__(self, guide: Guide, prev: PrevGeometry, history: Tensor, cfg: ReprojectConfig, zref: Tensor):
        self.g, self.p, self.cfg = guide, prev, cfg
        self.h, self.w = prev.depth.shape[-2:]
        parts = [history, prev.depth, prev.normal, prev.hit]
        if cfg.use_object_id and prev.object_id is not None and guide.object_id is not None:
            parts.append(prev.object_id)
        self.packed = torch.cat([t.to(history.dtype) for t in parts], 1)
        self.nh = history.shape[1]
        self.zref = zref

    def read(self, x: Tensor, y: Tensor) -> tuple[Tensor, Tensor]:
        """(history (B, C, H, W), validity (B, 1, H, W) in [0, 1]) of the taps at integer coordinates x, y."""
        on = ((x >= 0) & (x < self.w) & (y >= 0) & (y < self.h)).to(self.g.depth.dtype)
        idx = (y.clamp(0, self.h - 1) * self.w + x.clamp(0, self.w - 1)).long()
        v = _gather(self.packed, idx)
        nh, cfg, g = self.nh, self.cfg, self.g
        hist, z, n, hit = v[:, :nh], v[:, nh:nh + 1], v[:, nh + 1:nh + 4], v[:, nh + 4:nh + 5]  # packed in __init__
        t = cfg.temperature
        rz = (z - self.zref).abs() / (g.dz + 0.01)
        rn = vector_length(n - g.normal) / (g.dn + 0.01)
        valid = on * hit * g.hit * soft_step(cfg.depth_tolerance - rz, t) * soft_step(cfg.normal_tolerance - rn, t)
        if v.shape[1] > nh + 5:
            valid = valid * ((v[:, nh + 5:nh + 6] - g.object_id).abs() < 0.5).to(valid.dtype)
        return hist, valid


def reproject(coords: Tensor, guide: Guide, prev: PrevGeometry, history: Tensor,
              cfg: ReprojectConfig, at: Tensor | None = None) -> tuple[Tensor, Tensor]:
    """Bilinear backward reprojection with renormalised valid taps, then a 3x3 search, else no history.

    Args:
        coords: previous-buffer coordinates (B, 2, H, W) of this pixel's sample, from :func:`previous_coords`
            (pixel i centred at i): where the geometry tests read.
        guide: this frame's geometry; prev: the previous frame's geometry.
        history: the previous frame's buffers to carry, packed along C (B, C, H, W), finite.
        at: where the history is read, (B, 2, H, W) from :func:`history_coords` (module docstring); None: at
            ``coords`` too (one footprint for both).

    Returns:
        (history read at this frame's pixels (B, C, H, W), confidence (B, 1, H, W): 1 = valid history, 0 = reset;
        soft between when ``cfg.temperature > 0``). Where confidence is 0 the history is 0, never NaN.
    """
    zref = reference_depth(guide, prev)
    if at is None:
        return _reproject(coords, guide, prev, history, cfg, zref)
    _, seen = _reproject(coords, guide, prev, torch.zeros_like(history[:, :1]), cfg, zref)  # the geometry tests
    hist, conf = _reproject(at, guide, prev, history, cfg, zref)
    conf = conf * seen
    return torch.where(conf > 0, hist, torch.zeros_like(hist)), conf


def _reproject(coords: Tensor, guide: Guide, prev: PrevGeometry, history: Tensor,
               cfg: ReprojectConfig, zref: Tensor) -> tuple[Tensor, Tensor]:
    taps = _Taps(guide, prev, history, cfg, zref)
    cx, cy = coords[:, 0:1], coords[:, 1:2]
    x0, y0 = torch.floor(cx), torch.floor(cy)
    fx, fy = cx - x0, cy - y0
    x0i, y0i = x0.long(), y0.long()
    acc = torch.zeros_like(history)
    wsum = torch.zeros_like(cx)
    # bilinear weights: tap (x0 + i, y0 + j) gets (i ? fx : 1 - fx) * (j ? fy : 1 - fy)
    for j in (0, 1):
        for i in (0, 1):
            w = (fx if i else 1 - fx) * (fy if j else 1 - fy)
            hist, valid = taps.read(x0i + i, y0i + j)
            w = w * valid
            acc = acc + w * hist
            wsum = wsum + w
    t_sum = cfg.temperature * cfg.min_weight
    ok = soft_step(wsum - cfg.min_weight, t_sum)
    out = acc / wsum.clamp_min(1e-6) * ok
    if not cfg.fallback_3x3:
        return out, ok
    # Falcor: no valid bilinear footprint -> average the valid pixels of a 3x3 search around the nearest tap
    xn, yn = torch.floor(cx + 0.5).long(), torch.floor(cy + 0.5).long()
    acc3 = torch.zeros_like(history)
    cnt = torch.zeros_like(cx)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            hist, valid = taps.read(xn + dx, yn + dy)
            acc3 = acc3 + valid * hist
            cnt = cnt + valid
    ok3 = soft_step(cnt - 0.5, cfg.temperature)
    out3 = acc3 / cnt.clamp_min(1e-6) * ok3
    conf = ok + (1 - ok) * ok3
    return out + (1 - ok) * out3, conf
