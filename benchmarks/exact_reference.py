"""An exact reference through each classical method: PSNR of the output against its own input (docs/DENOISERS.md).

    python benchmarks/exact_reference.py            # every method at its defaults, and ReLAX with NRD's pre-pass
    python benchmarks/exact_reference.py --jittered # a static view rendered under Halton jitter, both conventions

The conformance room's 256-spp reference of frame 0 is fed as the colour of a static view (frame 0's G-buffers,
zero motion) for 60 frames, as tests/test_denoise_invariants.py does; printed: the first and the last frame.
That input repeats one jitter, so it cannot see how a history is read when the jitter changes. ``--jittered``
renders what tests/test_history_convention.py renders (a static glossy_gallery at 32x32, 32 frames of 512 paths
through each Halton-jittered pixel centre, direct light; the reference 8192 paths over each pixel's box) and
prints, for each temporal method with its history read at the pixel centre (default) and at the jittered sample
(``history_at_sample``): PSNR against the reference on the pixels whose 3x3 neighbourhood shows one object in
every frame, at frames 0, 8, 16 and 31, and the high-frequency energy of the mean of frames 24-31 over the
reference's.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

import torch
import torch.nn.functional as F

from rtdenoise.denoise import method as method_module
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.metrics import psnr, tonemap
from rtdenoise.sequence import Sequence

ROOM = Path(__file__).resolve().parents[1] / "tests" / "data" / "conformance" / "room_x1"
CASES = [("bilateral", {}, None), ("bilateral", {}, 1), ("bilateral", {}, 10**6),
         ("svgf", {}, None), ("asvgf", {}, None), ("relax", {}, None),
         ("relax", {"prepass_radius_diffuse": 30.0, "prepass_radius_specular": 50.0}, None)]


def jittered() -> None:
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.mitsuba_env import init_mitsuba
    from rtdenoise.data_gen.render import render_jobs

    init_mitsuba()
    root = Path(tempfile.mkdtemp(prefix="exact_jittered_"))
    static = {"family": "glossy_gallery", "seed": 1, "params": {"speed": 0.0}, "output_size": (32, 32), "max_depth": 2}
    render_jobs([SequenceConfig(name="input", frames=32, spp=512, reference_spp=0, **static).job(),
                 SequenceConfig(name="reference", frames=1, spp=1, reference_spp=8192, **static).job()], root,
                progress=False)
    seq, ref = Sequence(root / "input"), Sequence(root / "reference").reference(0).color
    ids = torch.stack([seq.frame(i, channels=["object_id", "depth"]).object_id for i in range(len(seq))])
    same = (ids == ids[:1]).all(0).float()
    mask = ((-F.max_pool2d(-same, 3, 1, 1) > 0.5) & (ids[0] >= 0)).expand(-1, 3, -1, -1)

    def masked_psnr(x):
        return float(10 * torch.log10(1 / ((tonemap(x) - tonemap(ref))[mask] ** 2).mean()))

    def high_frequency(x):
        t = tonemap(x)
        return float(((t - F.avg_pool2d(F.pad(t, (1, 1, 1, 1), mode="replicate"), 3, 1))[mask] ** 2).mean())

    mean_in = sum(seq.frame(i, channels=["color"]).color for i in range(len(seq))) / len(seq)
    print(f"stable pixels {float(mask.float().mean()):.3f}; the mean of the 32 inputs {masked_psnr(mean_in):.2f} dB")
    for name in ("svgf", "asvgf", "relax"):
        for at_sample in (False, True):
            d = Denoiser(name, method_module(name).Params(history_at_sample=at_sample))
            with torch.no_grad():
                outs = [o for _, o, _ in d.run_sequence(seq)]
            frames = " ".join(f"{i}: {masked_psnr(outs[i]):5.2f}" for i in (0, 8, 16, 31))
            late = high_frequency(sum(outs[24:]) / 8) / high_frequency(ref)
            print(f"{name:6s} history at the {'sample' if at_sample else 'centre'}  PSNR dB frames {frames}, "
                  f"high-frequency energy of frames 24-31 / reference {late:.3f}")


def main() -> None:
    torch.set_num_threads(1)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jittered", action="store_true", help="the static view rendered under Halton jitter")
    if parser.parse_args().jittered:
        jittered()
        return
    seq = Sequence(ROOM)
    ref = seq.reference(0, channels=("color", "diffuse", "specular"))
    for name, over, spp in CASES:
        d = Denoiser(name, method_module(name).Params(**over))
        f = seq.frame(0)  # every channel: each method reads what it needs
        f = dataclasses.replace(f, color=ref.color, diffuse=ref.diffuse, specular=ref.specular,
                                reshade=ref.color, motion=torch.zeros_like(f.motion))
        f.extras = {"spp": seq.meta.reference_spp if spp is None else spp}  # what the input is: a 256-spp render
        with torch.no_grad():
            outs, _ = d([dataclasses.replace(f, index=i) for i in range(60)])
        said = f"spp {seq.meta.reference_spp if spp is None else spp}"
        print(f"{name:9s} {str(over or 'defaults'):62s} {said:12s} frame 0 {float(psnr(outs[0], ref.color)):5.1f} dB, "
              f"frame 59 {float(psnr(outs[-1], ref.color)):5.1f} dB")


if __name__ == "__main__":
    main()
