"""A-SVGF's two gradient sources, for docs/DENOISERS.md (prints; not a test).

    .venv/bin/python benchmarks/bench_gradient_samples.py [--size 64] [--frames 8] [--no-lambda]

1. render cost per frame (llvm_ad_rgb, 1 spp, max_depth 6, family smoke, median over frames 1..--frames rendered in
   order, each with its own seed as in a sequence render, the configurations interleaved frame by frame): the
   frame without gradients, + ``reshade`` (the whole previous frame re-rendered), + ``gradient_samples`` with
   frame t-1's buffers given (what the render loop reads from t-1's file) and without (rendered again);
2. lambda statistics of both sources on the three cases of tests/test_asvgf_forward_gradients.py (same scenes,
   sizes and regions): a rigidly moving diffuse object (max_depth 2 and 4), an orbit over static glossy spheres, a
   light switching on.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rtdenoise.data_gen.mitsuba_env import init_mitsuba  # noqa: E402
from rtdenoise.motion import previous_pixel  # noqa: E402

LUMA = np.array([0.2126, 0.7152, 0.0722])


def render_cost(size: int, frames: int) -> dict[str, float]:
    """Median seconds per frame over frames 1..frames of one sequence per configuration, the configurations
    interleaved frame by frame (the machine's load drifts); gradient_samples gets t-1's buffers from the frame
    before, as render_jobs gets them from t-1's file, or renders them again."""
    from rtdenoise.data_gen import render, scenes
    from rtdenoise.data_gen.gradient_samples import PreviousFrame

    src = scenes.make_scene("smoke")
    configs = {"frame without gradients": {}, "+ reshade": {"reshade": True},
               "+ gradient_samples (t-1 buffers given)": {"gradient_samples": True},
               "+ gradient_samples (t-1 rendered again)": {"gradient_samples": True}}
    settings = {k: render.RenderSettings(frames=frames + 1, output_size=(size, size), spp=1, reference_spp=0, **kw)
                for k, kw in configs.items()}
    previous = PreviousFrame.of_channels(render.render_frame(src, 0, settings["frame without gradients"])[0])
    for st in settings.values():  # warm-up: every kernel compiled once
        render.render_frame(src, 1, st)
    times: dict[str, list[float]] = {k: [] for k in configs}
    for t in range(1, frames + 1):
        for label, st in settings.items():
            t0 = time.perf_counter()
            ch, _ = render.render_frame(src, t, st, previous=previous if "given" in label else None)
            times[label].append(time.perf_counter() - t0)
        previous = PreviousFrame.of_channels(ch)
    return {k: float(np.median(v)) for k, v in times.items()}


# ----------------------------------------------------------------------------------------------------- lambda
def lambdas(folder: Path, forward: bool) -> list[np.ndarray]:
    from rtdenoise.denoise import method as method_module
    from rtdenoise.sequence import Sequence

    seq, impl = Sequence(folder), method_module("asvgf")
    params, state, out = impl.Params(forward_gradients=forward), None, []
    for i in range(len(seq)):
        _, state = impl.step(seq.frame(i), state, params)
        if i > 0:
            out.append(state.antilag[0, 0].numpy())
    return out


def render_case(root: Path, name: str, **cfg) -> Path:
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.render import render_jobs

    opts = {"frames": 3, "spp": 1, "max_depth": 4, "reshade": True, "gradient_samples": True, "seed": 0, **cfg}
    render_jobs([SequenceConfig(name=name, **opts).job()], root, progress=False)
    return root / name


def ids(folder: Path, *names: str) -> list[int]:
    from rtdenoise.sequence import Sequence

    objects = Sequence(folder).meta.scene["objects"]
    return [objects.index(n) + 1 for n in names]


def oid_of(folder: Path, i: int) -> np.ndarray:
    from rtdenoise.sequence import Sequence

    return Sequence(folder).frame(i, ["object_id"]).object_id[0, 0].numpy().astype(int)


def dilate(mask: np.ndarray, px: int) -> np.ndarray:
    return F.max_pool2d(torch.from_numpy(mask.astype(np.float32))[None, None], 2 * px + 1, 1, px)[0, 0].numpy() > 0.5


def row(label: str, fwd: list[float], re: list[float]) -> str:
    f = ", ".join(f"{v:.3f}" for v in fwd)
    r = ", ".join(f"{v:.3f}" for v in re)
    return f"  {label:58s} forward {f:14s} reshade {r}"


def lambda_stats(root: Path) -> None:
    from rtdenoise.sequence import Sequence

    for depth in (2, 4):
        folder = render_case(root, f"rigid_d{depth}", family="disocclusion", params={"speed": 0.1, "shake": 0.0},
                             output_size=(96, 96), reference_spp=0, max_depth=depth)
        (occ,) = ids(folder, "occluder")
        fwd, re = lambdas(folder, True), lambdas(folder, False)
        on = [oid_of(folder, i) == occ for i in (1, 2)]
        print(row(f"rigid occluder 96x96 max_depth {depth}: mean on the object, frames 1, 2",
                  [fwd[k][on[k]].mean() for k in range(2)], [re[k][on[k]].mean() for k in range(2)]))
    folder = render_case(root, "orbit", family="glossy_gallery", params={"speed": 0.0}, output_size=(64, 64),
                         reference_spp=64, camera={"path": "orbit", "origin": [0, 1.1, 4.5], "target": [0, 0.6, 0],
                                                   "fov_x": 50, "speed": 4.0})
    seq = Sequence(folder)
    spheres = ids(folder, "sphere0", "sphere1", "sphere2", "sphere3")
    walls = ids(folder, "floor", "ceiling", "back", "left", "right")
    fwd, re = lambdas(folder, True), lambdas(folder, False)
    lum = [np.einsum("c,chw->hw", LUMA, seq.reference(i).color[0].numpy()) for i in range(len(seq))]
    stats = {"moved": ([], []), "far": ([], []), "walls": ([], []), "spheres": ([], [])}
    for i in (1, 2):
        oid, oid_prev = oid_of(folder, i), oid_of(folder, i - 1)
        m = seq.frame(i, ["motion"]).motion[0].numpy()
        px, py, inside = previous_pixel(m)
        now, before = lum[i], lum[i - 1][py, px]
        sphere = np.isin(oid, spheres)
        masks = {"moved": sphere & inside & (oid_prev[py, px] == oid) & (np.abs(now - before) > 0.5 * np.maximum(now, before)),
                 "far": np.isin(oid, walls) & ~dilate(sphere, 6), "walls": np.isin(oid, walls), "spheres": sphere}
        for k, mk in masks.items():
            stats[k][0].append(fwd[i - 1][mk].mean())
            stats[k][1].append(re[i - 1][mk].mean())
    labels = {"moved": "orbit 64x64: sphere pixels whose reference changed > 50 %", "far": "orbit: walls > 6 px from a sphere",
              "walls": "orbit: all wall pixels", "spheres": "orbit: all glossy-sphere pixels"}
    for k, label in labels.items():
        print(row(label + ", frames 1, 2", *stats[k]))
    folder = render_case(root, "switch", family="light_switch", params={"switch_at": 2, "shake": 0.0},
                         output_size=(48, 48), reference_spp=32)
    seq = Sequence(folder)
    fwd, re = lambdas(folder, True), lambdas(folder, False)
    before, now = (np.einsum("c,chw->hw", LUMA, seq.reference(i).color[0].numpy()) for i in (1, 2))
    lit = (now > 2 * before + 0.01) & (oid_of(folder, 2) > 0)
    print(row("light switch 48x48: lit region at the switch (frame 2)", [fwd[1][lit].mean()], [re[1][lit].mean()]))
    print(row("light switch: whole frame at the switch (frame 2)", [fwd[1].mean()], [re[1].mean()]))
    print(row("light switch: max over the frame before (frame 1)", [fwd[0].max()], [re[0].max()]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--no-lambda", action="store_true", help="only the render cost")
    a = ap.parse_args()
    print("variant:", init_mitsuba())
    torch.set_num_threads(1)
    print(f"== render seconds per frame, smoke {a.size}x{a.size}, 1 spp, max_depth 6, median of frames 1..{a.frames} ==")
    cost = render_cost(a.size, a.frames)
    base = cost["frame without gradients"]
    for k, v in cost.items():
        print(f"  {k:44s} {v:.3f} s" + ("" if v is base else f"  (extra {v - base:+.3f} s)"))
    if not a.no_lambda:
        print("== lambda (A-SVGF defaults), forward-projected gradient_samples vs reshade ==")
        with tempfile.TemporaryDirectory() as d:
            lambda_stats(Path(d))


if __name__ == "__main__":
    main()
