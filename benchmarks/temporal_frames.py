"""Per-frame PSNR of temporal methods against the noisy input, and how well the motion channel carries references.

    python benchmarks/temporal_frames.py out/data/blender_val/interior_x1 [...] [--method svgf --method relax]

Per sequence and frame t: PSNR (dB, vs the reference) of the noisy input and of each method, and the
reprojection check of docs/DATA.md ("Blender val set"): reference t-1 warped to frame t by the motion channel
(rtdenoise.resample.warp_previous_output, bilinear, what the methods do with their own output) against
reference t, on the hit pixels whose history is on screen, beside the same with zero motion and with the motion's sign flipped. A motion
channel in the right convention gives the highest of the three; a wrong sign or unit shows as the flipped or
zero column winning. Then each method's squared error per object (``scene.objects``) and frame: where error grows
over the frames. ``--map`` writes, for the first method and the frames of ``--map-frames``, rows of noisy |
reference | output | |error| x 4 | signed error x 4 (red: output brighter than the reference, blue: darker).
Scale 1 sequences only (motion is in input pixels).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch
from PIL import Image

from rtdenoise.app.methods import run_method
from rtdenoise.metrics import psnr, tonemap
from rtdenoise.resample import warp_previous_output
from rtdenoise.sequence import Sequence


def masked_psnr(a: torch.Tensor, b: torch.Tensor, mask: torch.Tensor) -> float:
    """rtdenoise.metrics.psnr (tonemapped, peak 1) over the pixels of ``mask``."""
    m = mask.expand_as(a)
    mse = ((tonemap(a) - tonemap(b))[m].double() ** 2).mean().clamp_min(1e-12)
    return float(10 * torch.log10(1.0 / mse))


def reprojection(seq: Sequence, t: int) -> dict[str, float]:
    """PSNR of reference t-1 carried to frame t by motion, by zero motion and by -motion, on pixels that are hits
    with on-screen history under the given motion (the same mask for all three)."""
    f = seq.frame(t, ["motion", "depth"])
    prev, cur = seq.reference(t - 1).color.float(), seq.reference(t).color.float()
    motion = f.motion.float()
    warped, inside = warp_previous_output(prev, motion, 1.0)
    mask = (inside > 0) & (f.depth > 0)
    still, _ = warp_previous_output(prev, torch.zeros_like(motion), 1.0)
    flipped, _ = warp_previous_output(prev, -motion, 1.0)
    return {"motion": masked_psnr(warped, cur, mask), "zero": masked_psnr(still, cur, mask),
            "flipped": masked_psnr(flipped, cur, mask), "pixels": int(mask.sum()),
            "mean_motion_px": float(motion.norm(dim=1)[mask[:, 0]].mean())}


def error_by_object(seq: Sequence, outputs: list[torch.Tensor]) -> dict[str, list[float]]:
    """{object name: per frame, its pixels' share of the frame's tonemapped MSE (sum over its pixels / all pixels)}."""
    names = {v: k for k, v in seq.meta.scene.get("objects", {}).items()} | {0: "background"}
    rows = {n: [] for n in names.values()}
    for t, out in enumerate(outputs):
        se = ((tonemap(out) - tonemap(seq.reference(t).color)) ** 2).mean(1)[0]
        ids = seq.frame(t, ["object_id"]).object_id[0, 0].round().long()
        for k, n in names.items():
            rows[n].append(float(se[ids == k].sum() / se.numel()))
    return rows


def error_map(seq: Sequence, outputs: list[torch.Tensor], frames: list[int], zoom: int = 3) -> np.ndarray:
    rows = []
    for t in frames:
        ref, out = tonemap(seq.reference(t).color), tonemap(outputs[t])
        err = (out - ref).mean(1, keepdim=True) * 4
        signed = torch.cat([err.clamp(0, 1), torch.zeros_like(err), (-err).clamp(0, 1)], 1)
        rows.append(torch.cat([tonemap(seq.frame(t, ["color"]).color), ref, out,
                               err.abs().clamp(0, 1).expand(-1, 3, -1, -1), signed], 3)[0])
    img = (torch.cat(rows, 1).permute(1, 2, 0).numpy().clip(0, 1) * 255 + 0.5).astype(np.uint8)
    return img.repeat(zoom, 0).repeat(zoom, 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sequences", type=Path, nargs="+")
    ap.add_argument("--method", action="append", default=None, help="methods to score per frame (default svgf, relax)")
    ap.add_argument("--json", type=Path, default=None, help="also write the numbers here")
    ap.add_argument("--map", type=Path, default=None, help="error-map PNG of the first method (first sequence)")
    ap.add_argument("--map-frames", type=int, nargs="+", default=[1, 3, 5])
    a = ap.parse_args()
    methods = a.method or ["svgf", "relax"]
    doc = {}
    for path in a.sequences:
        seq = Sequence(path)
        refs = [seq.reference(i).color for i in range(len(seq))]
        rows = {"noisy": [float(psnr(seq.frame(i, ["color"]).color, refs[i])) for i in range(len(seq))]}
        by_object = {}
        for m in methods:
            frames, _ = run_method(m, seq)
            outputs = [o for _, o, _ in frames]
            rows[m] = [float(psnr(o, r)) for o, r in zip(outputs, refs)]
            by_object[m] = error_by_object(seq, outputs)
            if a.map is not None and m == methods[0] and path == a.sequences[0]:
                Image.fromarray(error_map(seq, outputs, a.map_frames)).save(a.map)
        rep = [reprojection(seq, t) for t in range(1, len(seq))]
        doc[path.name] = {"psnr": rows, "reprojection": rep, "mse_by_object": by_object}
        print(f"\n{path.name}: PSNR per frame (dB)")
        print("frame  " + "  ".join(f"{k:>7}" for k in rows))
        for i in range(len(seq)):
            print(f"{i:5d}  " + "  ".join(f"{rows[k][i]:7.2f}" for k in rows))
        print("reference t-1 -> t (PSNR dB on hits with on-screen history): motion / zero / -motion, mean |motion| px")
        for t, r in enumerate(rep, 1):
            print(f"{t:5d}  {r['motion']:7.2f} {r['zero']:7.2f} {r['flipped']:7.2f}   {r['mean_motion_px']:.2f}")
        for m, table in by_object.items():
            print(f"{m}: squared error per object, share of the frame's MSE x 1e3, frames 0..{len(seq) - 1}")
            for n, v in table.items():
                print(f"  {n[:14]:14s} " + " ".join(f"{x * 1e3:6.2f}" for x in v))
    if a.json:
        a.json.write_text(json.dumps(doc, indent=1))


if __name__ == "__main__":
    main()
