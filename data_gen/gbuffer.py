"""Primary rays from the camera and the G-buffers at their first hit (``scene.ray_intersect``).

Rays are ours, not the sensor's: pixel (i, j) of a W x H frame is sampled at (i + 0.5 + jx, j + 0.5 + jy), which
inverts format v1's projection (rtdenoise/camera.py):
    c.x / c.z = (0.5 - x / W) 2 tan(fov_x / 2),   c.y / c.z = (0.5 - y / H) 2 tan(fov_x / 2) H / W.
The noisy colour traces these same rays, so colour and G-buffers of a pixel share the primary hit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import drjit as dr
import mitsuba as mi
import numpy as np


@dataclass(frozen=True)
class CameraState:
    to_world: np.ndarray  # 4x4 float64, Mitsuba convention
    fov_x: float
    near: float = 0.01
    far: float = 1000.0

    def meta(self) -> dict:
        return {"to_world": self.to_world.tolist(), "fov_x": self.fov_x, "near": self.near, "far": self.far}


def ray_directions(cam: CameraState, size: tuple[int, int], x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """World directions (N, 3), unnormalised with camera-space z = 1, through continuous pixel positions x, y."""
    w, h = size
    tan_half = math.tan(math.radians(cam.fov_x) / 2)
    dc = np.stack([(0.5 - x / w) * 2 * tan_half, (0.5 - y / h) * 2 * tan_half * h / w, np.ones_like(x)], -1)
    return dc @ cam.to_world[:3, :3].T


ALIGN = 64  # bytes: drjit's LLVM backend emits aligned vector loads only for inputs it finds 32-byte aligned


def aligned(a: np.ndarray, dtype) -> np.ndarray:
    """A contiguous copy of ``a`` at an ALIGN-byte address. drjit reads numpy inputs in place and compiles their
    alignment into the kernel, so numpy's varying 16-byte alignment would make every launch a new kernel (measured:
    0.3 s of LLVM compilation per path-tracing launch at 64x64, instead of a cache hit)."""
    a = np.asarray(a, dtype).ravel()
    buf = np.empty(a.nbytes + ALIGN, np.uint8)
    start = -buf.ctypes.data % ALIGN
    out = buf[start:start + a.nbytes].view(dtype)
    out[:] = a
    return out


def make_rays(cam: CameraState, size: tuple[int, int], x: np.ndarray, y: np.ndarray):
    """One mi.Ray3f holding all rays (vectorized variants) or a list of scalar rays (scalar_rgb)."""
    d = ray_directions(cam, size, np.asarray(x, np.float64), np.asarray(y, np.float64))
    length = np.linalg.norm(d, axis=-1, keepdims=True)
    o = cam.to_world[:3, 3] + d * cam.near  # the near plane, as Mitsuba's perspective sensor starts its rays
    d = d / length
    maxt = (cam.far - cam.near) * length[:, 0]
    if mi.variant().startswith("scalar"):
        o32, d32, t32 = o.astype(np.float32), d.astype(np.float32), maxt.astype(np.float32)
        return [mi.Ray3f(mi.Point3f(*map(float, o32[i])), mi.Vector3f(*map(float, d32[i])), float(t32[i])) for i in range(len(o32))]
    return mi.Ray3f(mi.Point3f(*(aligned(o[:, k], np.float32) for k in range(3))),
                    mi.Vector3f(*(aligned(d[:, k], np.float32) for k in range(3))), mi.Float(aligned(maxt, np.float32)))


def pixel_grid(size: tuple[int, int], jitter: tuple[float, float] = (0.0, 0.0), repeat: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Sample positions, row-major (y outer), each pixel ``repeat`` times in a row: pixel centre + jitter."""
    w, h = size
    ys, xs = np.meshgrid(np.arange(h, dtype=np.float64) + 0.5 + jitter[1], np.arange(w, dtype=np.float64) + 0.5 + jitter[0], indexing="ij")
    return np.repeat(xs.ravel(), repeat), np.repeat(ys.ravel(), repeat)


# ------------------------------------------------------------------------------------------------- materials
@dataclass(frozen=True)
class Material:
    """What the G-buffers need of a shape's BSDF, read through ``mi.traverse`` and the BSDF flags."""

    has_diffuse: bool
    has_specular: bool  # a glossy or delta lobe
    transmissive: bool  # a dielectric: its specular lobe carries reflection and refraction
    f0: tuple[float, float, float]  # normal-incidence Fresnel reflectance of the specular lobe
    roughness: float  # linear; GGX alpha = roughness^2; 0 for smooth lobes, 1 where there is no specular lobe
    roughness_texture: object = None  # the mi.Texture of a textured alpha: roughness = sqrt(alpha(uv)) per pixel


def _param(params, *names):
    for n in names:
        if n in params:
            v = params[n]
            return np.array(v, dtype=np.float64).reshape(-1)
    return None


# parameter prefixes of BSDFs that wrap others (mi.traverse names nested parameters "<prefix><name>")
_WRAPPERS = ("brdf_0.", "nested_bsdf.")  # twosided: its front side; mask, bumpmap, normalmap: the wrapped BSDF
_BLEND = ("bsdf_0.", "bsdf_1.")  # blendbsdf: two BSDFs mixed by "weight"
_SPECULAR_PARAMS = ("alpha", "alpha_u", "eta", "k")


def nested_prefix(keys) -> str:
    """The ``mi.traverse`` name prefix of the BSDF that carries the lobes: a twosided's front BSDF ("brdf_0."), a
    mask's / bumpmap's / normalmap's nested BSDF ("nested_bsdf."), of a blendbsdf the first nested BSDF with a
    specular parameter (alpha, eta, k), else its first; nested wrappers chain ("nested_bsdf.brdf_0."). "" for a
    plain BSDF."""
    keys, prefix = list(keys), ""
    while True:
        rest = [k[len(prefix):] for k in keys if k.startswith(prefix)]
        wrapper = next((w for w in _WRAPPERS if any(k.startswith(w) for k in rest)), None)
        if wrapper is None and any(k.startswith(_BLEND[0]) for k in rest):
            spec = [b for b in _BLEND if any(k.startswith(b) and set(k[len(b):].split(".")) & set(_SPECULAR_PARAMS) for k in rest)]
            wrapper = (spec or list(_BLEND))[0]
        if wrapper is None:
            return prefix
        prefix += wrapper


def material_of(bsdf: mi.BSDF) -> Material:
    flags = int(bsdf.flags())
    has_diffuse = bool(flags & int(mi.BSDFFlags.Diffuse))
    has_specular = bool(flags & (int(mi.BSDFFlags.Glossy) | int(mi.BSDFFlags.Delta)))
    # a mask's Null lobe passes light straight through (Mitsuba counts it in Delta): transmissive, as glass
    transmissive = bool(flags & (int(mi.BSDFFlags.GlossyTransmission) | int(mi.BSDFFlags.DeltaTransmission) | int(mi.BSDFFlags.Null)))
    if not has_specular:
        return Material(has_diffuse, False, False, (0.0, 0.0, 0.0), 1.0)
    params = mi.traverse(bsdf)
    prefix = nested_prefix(params.keys())
    p = {k[len(prefix):]: params[k] for k in params.keys() if k.startswith(prefix)}
    alpha = _param(p, "alpha.value", "alpha", "alpha_u.value", "alpha_u")
    eta, k = _param(p, "eta.value", "eta"), _param(p, "k.value", "k")
    if eta is None:
        f0 = np.full(3, 0.04)  # no index of refraction exposed: the common dielectric default
    elif k is not None:
        # conductor: Fresnel at normal incidence, |(eta - 1 + ik) / (eta + 1 + ik)|^2
        f0 = ((eta - 1) ** 2 + k**2) / ((eta + 1) ** 2 + k**2)
    else:
        f0 = ((eta - 1) / (eta + 1)) ** 2
    refl = _param(p, "specular_reflectance.value")
    if refl is not None:
        f0 = f0 * refl
    f0 = np.broadcast_to(f0, (3,))
    roughness = float(np.sqrt(alpha[0])) if alpha is not None else 0.0
    texture = None if alpha is not None else _alpha_texture(params, prefix)
    return Material(has_diffuse, True, transmissive, tuple(float(v) for v in f0), roughness, texture)


def _alpha_texture(params, nested: str = "") -> object:
    """The texture behind a non-uniform ``alpha`` (or ``alpha_u``) of the BSDF at name prefix ``nested``: the node
    owning its ``alpha.*`` parameters (mi.traverse records each parameter's owner), or None when it has none."""
    for prefix in (nested + "alpha.", nested + "alpha_u."):
        for key in params.keys():
            if key.startswith(prefix):
                node = params.properties[key][2]
                return node if isinstance(node, mi.Texture) else None
    return None


def textured_roughness(scene: mi.Scene, ray, object_id: np.ndarray, materials: dict[int, Material]) -> dict[int, np.ndarray]:
    """{object id: linear roughness (N,)} of the materials with a textured alpha, sqrt(alpha) evaluated at each
    primary hit's uv, the lookup the BSDF itself makes (valid only where ``object_id`` is that id)."""
    textured = {i: m.roughness_texture for i, m in materials.items() if m.roughness_texture is not None}
    if not textured or not (object_id > 0).any():
        return {}
    if isinstance(ray, list):  # scalar_rgb: one ray at a time
        out = {i: np.zeros(len(ray)) for i in textured}
        for n in np.flatnonzero(np.isin(object_id, list(textured))):
            si = scene.ray_intersect(ray[n], mi.RayFlags.All, True, True)
            out[int(object_id[n])][n] = float(textured[int(object_id[n])].eval_1(si, True))
        return {i: np.sqrt(np.clip(a, 0, None)) for i, a in out.items()}
    si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=True)
    out = {}
    for i, tex in textured.items():
        alpha = tex.eval_1(si, si.is_valid())
        dr.eval(alpha)
        out[i] = np.sqrt(np.clip(np.array(alpha, dtype=np.float64), 0, None))
    return out


def env_brdf_albedo(f0: np.ndarray, roughness: np.ndarray, n_dot_v: np.ndarray) -> np.ndarray:
    """Directional albedo of a GGX specular lobe: Karis' analytic fit of the split-sum environment BRDF
    ("Physically Based Shading on Mobile", Unreal Engine blog, 2014; after Lazarov 2013).

    f0 (3, N), roughness (N,) linear, n_dot_v (N,) -> (3, N).
    """
    r = roughness[None] * np.array([-1.0, -0.0275, -0.572, 0.022])[:, None] + np.array([1.0, 0.0425, 1.04, -0.04])[:, None]
    a004 = np.minimum(r[0] * r[0], np.exp2(-9.28 * n_dot_v)) * r[0] + r[1]
    scale, bias = -1.04 * a004 + r[2], 1.04 * a004 + r[3]
    return f0 * scale[None] + bias[None]


# --------------------------------------------------------------------------------------------------- G-buffers
@dataclass
class GBuffer:
    """Per-pixel arrays, pixels row-major: valid (N,), position/normal/albedo/specular_albedo (3, N), depth,
    roughness, object_id (N,), view direction (3, N) (unit, camera to surface)."""

    valid: np.ndarray
    position: np.ndarray
    normal: np.ndarray
    depth: np.ndarray
    albedo: np.ndarray
    specular_albedo: np.ndarray
    roughness: np.ndarray
    object_id: np.ndarray
    direction: np.ndarray


def shape_ids(scene: mi.Scene, si: mi.SurfaceInteraction3f, ids: dict[str, int]) -> mi.UInt32:
    """1-based object id of each hit (0 = miss), by comparing the hit's shape pointer with each scene shape."""
    out = dr.zeros(mi.UInt32, dr.width(si.t))
    for i, shape in enumerate(scene.shapes()):
        oid = ids.get(shape.id(), i + 1)
        out[si.is_valid() & (si.shape == mi.ShapePtr(shape))] = oid
    return out


def primary_hits(scene: mi.Scene, ray, ids: dict[str, int]):
    """(valid (N,), p (3, N), shading normal (3, N), diffuse reflectance (3, N), object id (N,), direction (3, N))."""
    if isinstance(ray, list):  # scalar_rgb: one ray at a time; a miss has no BSDF to call
        n_rays = len(ray)
        v, p, nrm, alb, oid = np.zeros(n_rays, bool), np.zeros((3, n_rays)), np.zeros((3, n_rays)), np.zeros((3, n_rays)), np.zeros(n_rays, np.int64)
        order = {s.id(): ids.get(s.id(), i + 1) for i, s in enumerate(scene.shapes())}
        for i, r in enumerate(ray):
            si = scene.ray_intersect(r, mi.RayFlags.All, True, True)
            if si.is_valid():
                v[i], p[:, i], nrm[:, i] = True, list(si.p), list(si.sh_frame.n)
                alb[:, i] = list(si.bsdf(r).eval_diffuse_reflectance(si, True))
                oid[i] = order[si.shape.id()]
        d = np.array([list(r.d) for r in ray], dtype=np.float64).T
        return v, p, nrm, alb, oid, d
    si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=True)
    valid = si.is_valid()
    albedo = si.bsdf(ray).eval_diffuse_reflectance(si, valid)
    oid = shape_ids(scene, si, ids)
    dr.eval(si.p, si.sh_frame.n, albedo, oid)
    return (np.array(valid, dtype=bool), np.array(si.p), np.array(si.sh_frame.n), np.array(albedo),
            np.array(oid, dtype=np.int64), np.array(ray.d, dtype=np.float64))


def gbuffer(scene: mi.Scene, ray, cam: CameraState, ids: dict[str, int], materials: dict[int, Material]) -> GBuffer:
    v, p, n, alb, ids_np, d = primary_hits(scene, ray, ids)
    per_pixel = textured_roughness(scene, ray, np.where(v, ids_np, 0), materials)
    p = np.where(v, p, 0).astype(np.float32)
    n = np.where(v, n, 0).astype(np.float32)
    alb = np.where(v, np.nan_to_num(alb), 0).astype(np.float32)
    fwd = cam.to_world[:3, 2]
    depth = np.where(v, (p.astype(np.float64) - cam.to_world[:3, 3, None]).T @ fwd, 0.0).astype(np.float32)

    # material tables indexed by object id (row 0: background)
    count = max(materials, default=0) + 1
    f0 = np.zeros((count, 3))
    rough = np.zeros(count)
    spec = np.zeros(count, bool)
    transmissive = np.zeros(count, bool)
    has_diffuse = np.zeros(count, bool)
    for i, m in materials.items():
        f0[i], rough[i], spec[i], transmissive[i], has_diffuse[i] = m.f0, m.roughness, m.has_specular, m.transmissive, m.has_diffuse
    # eval_diffuse_reflectance falls back to evaluating the whole BSDF where there is no diffuse lobe: not an albedo
    alb = np.where(has_diffuse[ids_np][None], alb, 0.0).astype(np.float32)
    rough_px = rough[ids_np]
    for i, r in per_pixel.items():
        rough_px = np.where(ids_np == i, r, rough_px)
    n_dot_v = np.clip(np.abs(np.sum(n.astype(np.float64) * d, 0)), 1e-4, 1.0)
    spec_alb = env_brdf_albedo(f0[ids_np].T, rough_px, n_dot_v)
    # a dielectric's specular lobe reflects and refracts: what it carries is ~all of the light, not F
    spec_alb = np.where(transmissive[ids_np][None], 1.0, spec_alb)
    spec_alb = np.where((spec[ids_np] & v)[None], spec_alb, 0.0).astype(np.float32)
    roughness = np.where(v, np.where(spec[ids_np], rough_px, 1.0), 0.0).astype(np.float32)
    return GBuffer(v, p, n, depth, alb, spec_alb, roughness, ids_np, d)
