"""Procedural bitmaps (numpy, float32 (H, W, C), linear) for albedo, roughness and the sky, and their Mitsuba dicts.

Every generator takes a ``numpy.random.Generator`` so a scene's textures follow from its seed. Texture bitmaps tile
(they wrap at the edges: value noise is built on a periodic lattice), so ``to_uv`` can repeat them. The sky is a
latitude-longitude map in Mitsuba's ``envmap`` layout: row 0 looks straight up (+y), the middle row is the
horizon, column u looks along (sin 2 pi u, 0, -cos 2 pi u) (envmap.cpp: u = atan2(x, -z) / 2 pi, v = acos(y) / pi).
"""

from __future__ import annotations

import numpy as np

from .animation import scale


def _periodic_upsample(grid: np.ndarray, size: int) -> np.ndarray:
    """Bilinear upsampling of a (n, n) lattice to (size, size), wrapping at the edges (so the result tiles)."""
    n = grid.shape[0]
    x = (np.arange(size) + 0.5) / size * n - 0.5
    i0 = np.floor(x).astype(int)
    f = x - i0
    i0, i1 = i0 % n, (i0 + 1) % n
    s = 3 * f**2 - 2 * f**3  # smoothstep: no visible lattice creases
    rows = grid[i0] * (1 - s)[:, None] + grid[i1] * s[:, None]
    return rows[:, i0] * (1 - s)[None] + rows[:, i1] * s[None]


def value_noise(rng: np.random.Generator, size: int = 128, cells: int = 4, octaves: int = 4) -> np.ndarray:
    """Fractal value noise in [0, 1], (size, size): ``octaves`` lattices from ``cells`` cells, each twice as fine
    and half as strong."""
    out = np.zeros((size, size))
    amp, total = 1.0, 0.0
    for o in range(octaves):
        n = min(cells * 2**o, size)
        out += amp * _periodic_upsample(rng.random((n, n)), size)
        total += amp
        amp *= 0.5
    out /= total
    lo, hi = out.min(), out.max()
    return (out - lo) / max(hi - lo, 1e-9)


def tiles(rng: np.random.Generator, size: int = 128, count: int = 4, grout: float = 0.06) -> np.ndarray:
    """Tile mask in [0, 1], (size, size): ``count`` x ``count`` tiles of random brightness 0.6-1 with grout 0."""
    u = (np.arange(size) + 0.5) / size * count
    cell = np.floor(u).astype(int)
    frac = u - cell
    edge = (frac < grout / 2) | (frac > 1 - grout / 2)
    shade = rng.uniform(0.6, 1.0, (count, count))
    out = shade[cell[:, None], cell[None, :]]
    return np.where(edge[:, None] | edge[None, :], 0.0, out)


def stripes(rng: np.random.Generator, size: int = 128, count: int = 6) -> np.ndarray:
    """Soft stripes in [0, 1] along a random one of the two axes, wobbled by noise."""
    u = (np.arange(size) + 0.5) / size
    wob = 0.08 * (value_noise(rng, size, 2, 2) - 0.5)
    s = 0.5 + 0.5 * np.sin(2 * np.pi * (count * u[None, :] + wob))
    return s if rng.random() < 0.5 else s.T


PATTERNS = ("noise", "tiles", "stripes")


def pattern(rng: np.random.Generator, kind: str, size: int = 128) -> np.ndarray:
    """One of PATTERNS as a (size, size) mask in [0, 1]."""
    if kind == "noise":
        return value_noise(rng, size, int(rng.integers(2, 9)), 4)
    if kind == "tiles":
        return tiles(rng, size, int(rng.integers(2, 9)), float(rng.uniform(0.03, 0.12)))
    if kind == "stripes":
        return stripes(rng, size, int(rng.integers(2, 12)))
    raise ValueError(f"pattern {kind!r} is not one of {PATTERNS}")


def colour_map(mask: np.ndarray, c0, c1) -> np.ndarray:
    """(H, W) mask in [0, 1] -> (H, W, 3) float32 blend of linear colours c0 (mask 0) and c1 (mask 1)."""
    c0, c1 = np.asarray(c0, np.float64), np.asarray(c1, np.float64)
    return (c0 + mask[..., None] * (c1 - c0)).astype(np.float32)


def roughness_to_alpha_map(mask: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """(H, W) mask -> (H, W, 1) float32 GGX alpha = roughness^2 with linear roughness from lo (0) to hi (1)."""
    r = lo + mask * (hi - lo)
    return (r**2)[..., None].astype(np.float32)


def bitmap(data: np.ndarray, repeat: float = 1.0) -> dict:
    """A Mitsuba ``bitmap`` texture of ``data`` (H, W, C) float32, ``raw`` (linear values, no sRGB decoding), bilinear,
    repeating ``repeat`` times across the shape's uv square. Scenes keep the array; mitsuba_dict hands Mitsuba a
    tensor of it."""
    data = np.ascontiguousarray(data, dtype=np.float32)
    if data.ndim != 3:
        raise ValueError(f"bitmap data must be (H, W, C), got shape {data.shape}")
    return {"type": "bitmap", "data": data, "raw": True, "filter_type": "bilinear", "wrap_mode": "repeat",
            "to_uv": scale((repeat, repeat, 1.0))}


def sky(width: int = 256, zenith=(0.25, 0.45, 0.9), horizon=(0.9, 0.95, 1.0), ground=(0.25, 0.22, 0.2),
        sun_u: float = 0.25, sun_v: float = 0.3, glow: float = 4.0) -> np.ndarray:
    """A clear-sky latitude-longitude map (width/2, width, 3), linear radiance: zenith-to-horizon gradient, a glow
    around the sun's direction (u, v in envmap coordinates, strength ``glow``), a flat ground colour below the
    horizon. The sun itself is left to a small emitter: a disc a few texels wide would be a firefly source that
    the envmap's importance sampling only partly tames."""
    h = width // 2
    v = (np.arange(h) + 0.5) / h
    u = (np.arange(width) + 0.5) / width
    theta, phi = v * np.pi, u * 2 * np.pi
    d = np.stack(np.broadcast_arrays(np.sin(theta)[:, None] * np.sin(phi)[None], np.cos(theta)[:, None],
                                     -np.sin(theta)[:, None] * np.cos(phi)[None]), -1)
    st, sp = sun_v * np.pi, sun_u * 2 * np.pi
    sun = np.array([np.sin(st) * np.sin(sp), np.cos(st), -np.sin(st) * np.cos(sp)])
    up = np.clip(d[..., 1], 0, 1)[..., None]
    out = np.asarray(horizon) + (np.asarray(zenith) - np.asarray(horizon)) * up**0.5
    cos_sun = np.clip(d @ sun, 0, 1)[..., None]
    out = out + glow * cos_sun**64 * np.array([1.0, 0.85, 0.6]) + 0.3 * cos_sun**4 * np.array([1.0, 0.9, 0.7])
    out = np.where(d[..., 1:2] < 0, np.asarray(ground), out)
    return out.astype(np.float32)


def sun_direction(sun_u: float, sun_v: float) -> np.ndarray:
    """World direction (unit) of envmap coordinates (u, v): where the sky's glow is centred."""
    st, sp = sun_v * np.pi, sun_u * 2 * np.pi
    return np.array([np.sin(st) * np.sin(sp), np.cos(st), -np.sin(st) * np.cos(sp)])
