"""PNG contact sheet of a sequence: one row per frame; colour, albedo, normal, motion, reference (+ specular, depth).

    python -m rtdenoise.data_gen.contact_sheet OUT/smoke_x1 [OUT/other_x1 ...] docs/img/data/smoke.png [--frames 0 2] [--tile 64]

Radiance is tonemapped (x/(1+x), sRGB, as rtdenoise.output); normals as 0.5 + 0.5 n; motion as a flow colour wheel
(hue = direction, saturation = length / the sheet's largest on-screen motion; black = off-screen, longer than the
frame); depth as 1 - depth/max (near = bright). Several sequences stack their rows in the order given (each with its
own motion scale).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from rtdenoise.output import save_png, tonemap_srgb
from rtdenoise.sequence import Sequence

COLUMNS = ("color", "albedo", "normal", "motion", "specular", "depth", "reference")


def _resize_nearest(img: np.ndarray, size: int) -> np.ndarray:
    c, h, w = img.shape
    ys = (np.arange(size) * h // size).clip(0, h - 1)
    xs = (np.arange(size) * w // size).clip(0, w - 1)
    return img[:, ys][:, :, xs]


def flow_colour(motion: np.ndarray, max_len: float) -> np.ndarray:
    """(2, H, W) motion -> (3, H, W) in [0, 1]: HSV with hue = angle, saturation = |m| / max_len, value 1."""
    angle = (np.arctan2(motion[1], motion[0]) / (2 * np.pi)) % 1.0
    sat = np.clip(np.hypot(motion[0], motion[1]) / max(max_len, 1e-6), 0, 1)
    i = np.floor(angle * 6).astype(int) % 6
    f = angle * 6 - np.floor(angle * 6)
    p, q, t = 1 - sat, 1 - sat * f, 1 - sat * (1 - f)
    one = np.ones_like(sat)
    table = [(one, t, p), (q, one, p), (p, one, t), (p, q, one), (t, p, one), (one, p, q)]
    rgb = np.zeros((3, *sat.shape))
    for k, (r, g, b) in enumerate(table):
        m = i == k
        rgb[0][m], rgb[1][m], rgb[2][m] = r[m], g[m], b[m]
    return rgb


def contact_sheet(path: str | Path, frames: list[int] | None = None, tile: int = 64) -> np.ndarray:
    seq = Sequence(path)
    frames = frames if frames is not None else sorted({0, len(seq) // 2, len(seq) - 1})
    w, h = seq.meta.input_size
    # motion longer than the frame lands off-screen (a cut, a point behind the previous camera): drawn black and
    # left out of the normalisation, so it does not wash out the rest of the sheet
    lengths = [np.hypot(*seq.frame(t, ["motion"]).motion[0].numpy()) for t in frames]
    max_motion = max(float(np.max(np.where(m <= w + h, m, 0))) for m in lengths)
    rows = []
    for t in frames:
        f = seq.frame(t, ["color", "albedo", "normal", "motion", "specular", "depth"])
        depth = f.depth[0].numpy()
        tiles = {
            "color": tonemap_srgb(f.color[0].numpy()),
            "albedo": np.clip(f.albedo[0].numpy(), 0, 1),
            "normal": np.where(np.abs(f.normal[0].numpy()).sum(0) > 0, 0.5 + 0.5 * f.normal[0].numpy(), 0.0),
            "motion": np.where(np.hypot(*f.motion[0].numpy()) <= w + h, flow_colour(f.motion[0].numpy(), max_motion), 0.0),
            "specular": tonemap_srgb(f.specular[0].numpy()),
            "depth": np.repeat(np.where(depth > 0, 1 - depth / max(depth.max(), 1e-6), 0.0), 3, 0),
            "reference": tonemap_srgb(seq.reference(t).color[0].numpy()) if seq.has_references() else np.zeros((3, 4, 4)),
        }
        rows.append(np.concatenate([_resize_nearest(np.asarray(tiles[c], dtype=np.float64), tile) for c in COLUMNS], 2))
    return np.concatenate(rows, 1)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sequences", type=Path, nargs="+", metavar="sequence")
    p.add_argument("out", type=Path)
    p.add_argument("--frames", type=int, nargs="*", default=None)
    p.add_argument("--tile", type=int, default=64)
    a = p.parse_args(argv)
    sheet = np.concatenate([contact_sheet(s, a.frames, a.tile) for s in a.sequences], 1)
    save_png(a.out, sheet, tonemap=False)
    print(f"wrote {a.out} (columns: {', '.join(COLUMNS)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
