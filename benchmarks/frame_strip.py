"""A picture of chosen frames of one sequence: rows are frames, columns reference | each method (tonemapped, PSNR).

    python benchmarks/frame_strip.py out/data/val96/light_switch_x1 --frames 7 8 15 \
        --method asvgf --method neural:models/checkpoints/unet_x1.pt --method asvgf+taa \
        --out docs/img/models/light_switch_x1_frames_7_8_15.png

A method is NAME[+taa][:MODEL][@KEY=VALUE,...] (classical parameter overrides, values in YAML, e.g.
``svgf@supersample_factors=false``); every method runs over the whole sequence (the temporal ones need the frames
before).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch
import yaml
from PIL import Image, ImageDraw

from rtdenoise.app.methods import run_method
from rtdenoise.metrics import psnr
from rtdenoise.output import tonemap_srgb
from rtdenoise.sequence import Sequence


def to_rgb8(x: torch.Tensor) -> np.ndarray:
    """The display mapping of every PNG this project writes (rtdenoise.output.tonemap_srgb)."""
    return (np.clip(tonemap_srgb(x[0].float()).transpose(1, 2, 0), 0, 1) * 255 + 0.5).astype(np.uint8)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sequence", type=Path)
    ap.add_argument("--frames", type=int, nargs="+", required=True)
    ap.add_argument("--method", action="append", required=True, help="NAME[+taa][:MODEL][@KEY=VALUE,...]")
    ap.add_argument("--zoom", type=int, default=2)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    seq = Sequence(a.sequence)
    refs = {i: seq.reference(i).color for i in a.frames}
    columns = [("reference", {i: refs[i] for i in a.frames})]
    for spec in a.method:
        spec, _, over = spec.partition("@")
        overrides = {k: yaml.safe_load(v) for k, v in (kv.split("=", 1) for kv in over.split(",") if kv)}
        name, _, model = spec.partition(":")
        base, taa = (name[:-4], True) if name.endswith("+taa") else (name, False)
        it, _ = run_method(base, seq, model=model or None, taa=taa, overrides=overrides or None)
        tag = "" if not model else Path(model).stem if Path(model).stem != "model" else Path(model).parent.name
        if over:
            tag = (tag + " " if tag else "") + over
        columns.append((name + (f" ({tag})" if tag else ""),
                        {i: o for i, o, _ in it if i in a.frames}))
    h, w = refs[a.frames[0]].shape[-2:]
    z, label = a.zoom, 14
    sheet = Image.new("RGB", (len(columns) * w * z, len(a.frames) * (h * z + label) + label), "white")
    draw = ImageDraw.Draw(sheet)
    for c, (name, outs) in enumerate(columns):
        draw.text((c * w * z + 2, 1), name, fill="black")
        for r, i in enumerate(a.frames):
            y0 = label + r * (h * z + label)
            img = Image.fromarray(to_rgb8(outs[i])).resize((w * z, h * z), Image.NEAREST)
            sheet.paste(img, (c * w * z, y0 + label))
            text = f"frame {i}" if c == 0 else f"{float(psnr(outs[i], refs[i])):.2f} dB"
            draw.text((c * w * z + 2, y0 + 1), text, fill="black")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    sheet.save(a.out)
    print(a.out)


if __name__ == "__main__":
    main()
