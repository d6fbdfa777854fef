"""Cost of the denoisers: ms/frame and peak memory per method (the classical filters, OIDN balanced, the tiny
network), eager vs torch.compile, as a ratio to OIDN balanced's ms at the same size; the cost of an SVGF tuning
step; the saving of A-SVGF's per-pixel level count, and of modelling only what the scene needs. Also
(``--figures``) the quality table and the PNG crops of docs/DENOISERS.md from the conformance sequences.

    python benchmarks/bench_denoise.py                      # eager, 256x256 and 1280x720, every method
    python benchmarks/bench_denoise.py --compile --rows main,tune   # + torch.compile (minutes per method and shape)
    python benchmarks/bench_denoise.py --figures docs/img/denoise
    python benchmarks/bench_denoise.py --rows remodulation    # supersampled vs this frame's remodulation factors
    python benchmarks/bench_denoise.py --rows upscale --sizes 640x360   # 2x: factors at output vs input size

Each measurement runs in its own process (peak memory = the rise of VmHWM over the resident size once inputs
and warm-up are done; Linux ``clear_refs`` resets the peak). Inputs are synthetic frames (denoise.synthetic):
timing only; their positions agree with their camera, so the temporal filters keep a history (a static view:
no pixel is young after 4 frames). Default: 1 torch thread (on this shared 2-core machine 2 threads were 20-30x
slower under load), and OIDN held to as many cores. Compiled: ``torch.compile(step, dynamic=False)``; "compile s"
is the warm-up frames' time above the timed median (compilation, and the recompile once a state exists), with
Inductor's on-disk cache (TORCHINDUCTOR_CACHE_DIR, default /tmp/torchinductor_$USER): a second run compiles faster.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
import time

SIZES = {"256x256": (256, 256), "640x360": (640, 360), "1280x720": (1280, 720)}


def _status(key: str) -> int:
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1]) * 1024
    return 0


def stepper(spec: dict):
    """step(frame, state) -> (output, state) for the spec's method: a classical filter, OIDN (pyoidn, single frame)
    or the recurrent network with random weights of its ``size`` (timing only); torch.compile'd (``dynamic=False``,
    Inductor's cache as configured: TORCHINDUCTOR_CACHE_DIR or its default) when ``spec["mode"]`` is "compiled",
    except OIDN."""
    import torch

    name, compiled = spec["method"], spec["mode"] == "compiled"
    if name.startswith("oidn-"):
        # OIDN runs its own thread pool, not torch's: held to ``threads`` cores (OIDN_NUM_THREADS and affinity)
        os.environ["OIDN_NUM_THREADS"] = str(spec["threads"])
        if hasattr(os, "sched_setaffinity"):
            os.sched_setaffinity(0, sorted(os.sched_getaffinity(0))[: spec["threads"]])
        from rtdenoise.models.oidn import oidn_denoise

        quality = name.split("-", 1)[1]
        return lambda f, state: (oidn_denoise(f, quality), None)
    if name.startswith("network-"):
        from rtdenoise.models.config import ModelConfig
        from rtdenoise.models.network import RecurrentDenoiser

        torch.manual_seed(0)
        model = RecurrentDenoiser(ModelConfig(size=name.split("-", 1)[1], scale=1.0)).eval()
        run = torch.compile(model, dynamic=False) if compiled else model
        return lambda f, state: run(f, state)
    from rtdenoise.denoise import method as method_module

    impl = method_module(name)
    params = impl.Params.from_dict(spec.get("params", {}))
    run = torch.compile(impl.step, dynamic=False) if compiled else impl.step
    return lambda f, state: run(f, state, params)


def worker(spec: dict) -> dict:
    import torch

    from rtdenoise.denoise.synthetic import synthetic_frame

    torch.set_num_threads(spec["threads"])
    if spec.get("tune"):
        return tune_worker(spec)
    w, h = spec["size"]
    n, warm = spec["frames"], spec["warmup"]
    frames = [synthetic_frame(w, h, i, specular=spec.get("specular", True), emission=spec.get("emission", True))
              for i in range(warm + n)]
    if spec.get("scale"):  # upscaling: the method returns output_size (its factors at output size by default)
        for f in frames:
            f.extras["output_size"] = (w * spec["scale"], h * spec["scale"])
    step = stepper(spec)
    state = None
    warm_ms = []
    with torch.no_grad():
        for f in frames[:warm]:
            t = time.perf_counter()
            _, state = step(f, None if spec.get("first_frame") else state)
            warm_ms.append((time.perf_counter() - t) * 1e3)
        try:
            with open("/proc/self/clear_refs", "w") as fh:
                fh.write("5")
        except OSError:
            pass
        base = _status("VmRSS")
        times, stats = [], []
        for f in frames[warm:]:
            t = time.perf_counter()
            _, state = step(f, None if spec.get("first_frame") else state)
            times.append((time.perf_counter() - t) * 1e3)
            if hasattr(state, "stats"):
                stats.append(state.stats)
        peak = _status("VmHWM")
    ms = sorted(times)[len(times) // 2]
    out = {"ms": ms, "ms_all": times, "peak_mb": max(0, peak - base) / 2 ** 20, "warmup_s": sum(warm_ms) / 1e3}
    if spec["mode"] == "compiled":  # the first call compiles (and recompiles once the state exists)
        out["compile_s"] = max(0.0, sum(warm_ms) - len(warm_ms) * ms) / 1e3
    if stats:
        for k in ("pixel_levels", "computed_pixel_levels", "full_pixel_levels", "sparse_levels"):
            out[k] = sum(s[k] for s in stats)
    return out


def tune_worker(spec: dict) -> dict:
    """One tuning step's cost: ``frames`` frames of the filter with every knob a tensor that requires grad, the
    loss their outputs' mean, forward + backward, against the same frames forward only (no grad)."""
    import torch

    from rtdenoise.denoise import method as method_module
    from rtdenoise.denoise.synthetic import synthetic_frame

    impl = method_module(spec["method"])
    w, h = spec["size"]
    frames = [synthetic_frame(w, h, i) for i in range(spec["frames"])]

    def clip(params) -> torch.Tensor:
        state, total = None, 0.0
        for f in frames:
            out, state = impl.step(f, state, params)
            total = total + out.mean() / len(frames)
        return total

    def forward() -> None:
        with torch.no_grad():
            clip(impl.Params())

    def forward_backward() -> None:
        p = impl.Params()
        for k in p.knob_names():
            getattr(p, k).requires_grad_(True)
        clip(p).backward()

    res = {}
    for label, fn in (("forward", forward), ("forward_backward", forward_backward)):
        fn()
        ts = []
        for _ in range(spec.get("repeats", 3)):
            t = time.perf_counter()
            fn()
            ts.append((time.perf_counter() - t) * 1e3)
        res[label + "_ms"] = sorted(ts)[len(ts) // 2]
    res["ratio"] = res["forward_backward_ms"] / res["forward_ms"]
    res["ms"], res["peak_mb"] = res["forward_backward_ms"], 0.0
    return res


def measure(spec: dict, timeout: float) -> dict:
    cmd = [sys.executable, __file__, "--worker", json.dumps(spec)]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"timeout after {timeout:.0f} s"}
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("{")]
    if r.returncode != 0 or not lines:
        return {"error": (r.stderr.strip().splitlines() or ["?"])[-1][:200]}
    return json.loads(lines[-1])


def row(label: str, spec: dict, res: dict, oidn_ms: dict) -> str:
    size = f"{spec['size'][0]}x{spec['size'][1]}"
    if "error" in res:
        return f"| {label} | {size} | {spec['mode']} | error: {res['error']} | | | | |"
    extra = ""
    if "pixel_levels" in res:
        extra = (f"asked {res['pixel_levels'] / res['full_pixel_levels']:.3f}, computed "
                 f"{res['computed_pixel_levels'] / res['full_pixel_levels']:.3f} of fixed 5 "
                 f"({res['sparse_levels']} compacted levels)")
    if "ratio" in res:  # the tuning step
        extra = (f"{spec['frames']} frames: forward {res['forward_ms']:.0f} ms, forward+backward "
                 f"{res['forward_backward_ms']:.0f} ms = {res['ratio']:.2f}x forward")
    oidn = oidn_ms.get(tuple(spec["size"]))
    ratio = f"{res['ms'] / oidn:.3f}" if oidn and "ratio" not in res else ""
    compile_s = f"{res['compile_s']:.0f}" if "compile_s" in res else ""
    peak = f"{res['peak_mb']:.0f}" if "ratio" not in res else ""
    return (f"| {label} | {size} | {spec['mode']} | {res['ms']:.1f} | {ratio} | {peak} | {compile_s} | {extra} |")


def run_benchmark(args) -> None:
    methods = args.methods.split(",")
    specs = []
    rows = args.rows.split(",")
    modes = ["eager"] + (["compiled"] if args.compile else [])
    compile_methods = args.compile_methods.split(",") if args.compile_methods else methods
    if "main" in rows:
        for mode in modes:
            for size in args.sizes.split(","):
                for m in methods:
                    if mode == "compiled" and (m.startswith("oidn-") or m not in compile_methods):
                        continue  # OIDN is not torch: nothing to compile
                    specs.append((m, {"method": m, "size": SIZES[size], "mode": mode}))
    if "tune" in rows:  # one tuning step of SVGF: 6 frames at 256x256, forward + backward against forward
        specs.append(("svgf tuning step", {"method": "svgf", "size": SIZES["256x256"], "mode": "eager", "tune": True,
                                           "frames_override": 6}))
    if "levels" in rows:
        for size in args.sizes.split(","):
            specs.append(("asvgf fixed 5 levels", {"method": "asvgf", "size": SIZES[size], "mode": "eager",
                                                   "params": {"adaptive_levels": False}}))
            specs.append(("asvgf adaptive 1-5", {"method": "asvgf", "size": SIZES[size], "mode": "eager"}))
            specs.append(("asvgf adaptive, every level compacted", {"method": "asvgf", "size": SIZES[size],
                                                                    "mode": "eager",
                                                                    "params": {"sparse_below": 1.0}}))
            specs.append(("asvgf adaptive, target_noise 0.5", {"method": "asvgf", "size": SIZES[size],
                                                               "mode": "eager", "params": {"target_noise": 0.5,
                                                                                           "sparse_below": 1.0}}))
    if "upscale" in rows:  # 2x: the factors accumulated at output size vs at input size then bicubic
        for size in args.sizes.split(","):
            for m in ("svgf", "asvgf", "relax"):
                if m in methods:
                    specs.append((f"{m} -> 2x, factors at output size", {"method": m, "size": SIZES[size],
                                                                         "mode": "eager", "scale": 2}))
                    specs.append((f"{m} -> 2x, factors at input size", {"method": m, "size": SIZES[size],
                                                                        "mode": "eager", "scale": 2,
                                                                        "params": {"factors_at_output": False}}))
    if "remodulation" in rows:  # what the supersampled remodulation factors cost (denoise/common/modulation.py)
        for size in args.sizes.split(","):
            for m in ("svgf", "asvgf", "relax"):
                if m in methods:
                    specs.append((f"{m} supersampled factors", {"method": m, "size": SIZES[size], "mode": "eager"}))
                    specs.append((f"{m} this frame's factors", {"method": m, "size": SIZES[size], "mode": "eager",
                                                                "params": {"supersample_factors": False}}))
    if "contents" in rows:
        s = SIZES[args.sizes.split(",")[0]]
        specs += [
            ("relax diffuse+specular", {"method": "relax", "size": s, "mode": "eager"}),
            ("relax no specular in scene", {"method": "relax", "size": s, "mode": "eager", "specular": False}),
            ("svgf with emission", {"method": "svgf", "size": s, "mode": "eager"}),
            ("svgf no emission in scene", {"method": "svgf", "size": s, "mode": "eager", "emission": False}),
            ("svgf single frame (no temporal)", {"method": "svgf", "size": s, "mode": "eager", "first_frame": True}),
        ]
    print(f"threads={args.threads} frames={args.frames} (median ms of the timed frames after {args.warmup} warm-up)")
    print("| method | size | mode | ms/frame | x OIDN balanced | peak MB | compile s | notes |")
    print("|---|---|---|---|---|---|---|---|")
    results, oidn_ms = [], {}
    for label, spec in specs:
        spec.update(threads=args.threads, frames=spec.pop("frames_override", args.frames), warmup=args.warmup)
        res = measure(spec, args.timeout)
        results.append({"label": label, **spec, **res})
        if spec["method"] == "oidn-balanced" and "ms" in res:
            oidn_ms[tuple(spec["size"])] = res["ms"]
        print(row(label, spec, res, oidn_ms), flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=1)


def figures(args) -> None:
    """Quality on the conformance sequences (PSNR / relMSE vs noisy, energy) and PNG crops."""
    import numpy as np
    import torch
    from PIL import Image

    from rtdenoise.denoise.common.upsample import to_output_size
    from rtdenoise.denoise.runner import Denoiser, load_params
    from rtdenoise.metrics import psnr, relmse
    from rtdenoise.output import tonemap_srgb
    from rtdenoise.sequence import Sequence

    torch.set_num_threads(args.threads)
    os.makedirs(args.figures, exist_ok=True)
    conf = args.conformance
    configs = [("bilateral", {}), ("svgf", {}), ("asvgf", {}), ("relax", {}),
               ("asvgf fixed 5", {"method": "asvgf", "adaptive_levels": False}),
               ("asvgf target_noise 0.5", {"method": "asvgf", "target_noise": 0.5})]
    print("| sequence | method | PSNR dB (noisy -> out), mean of 4 frames | relMSE | out/ref mean | ms/frame |")
    print("|---|---|---|---|---|---|")
    for name in ("room_x1", "room_x2"):
        seq = Sequence(os.path.join(conf, name))
        size = tuple(seq.meta.output_size)
        refs = [seq.reference(i).color for i in range(len(seq))]
        noisy = []
        for i in range(len(seq)):
            f = seq.frame(i, channels=["color"])
            noisy.append(to_output_size(f.color, size, f.jitter))
        tiles = {"noisy": noisy[-1], "reference": refs[-1]}
        for label, over in configs:
            m = over.get("method", label)
            p = load_params(m, None)
            if over:
                p = type(p).from_dict({**p.to_dict(), **{k: v for k, v in over.items() if k != "method"}})
            den = Denoiser(m, p)
            outs, ms = [], []
            for i, o, t in den.run_sequence(seq):
                outs.append(o)
                ms.append(t)
            pn = sum(float(psnr(a, r)) for a, r in zip(noisy, refs)) / len(refs)
            po = sum(float(psnr(a, r)) for a, r in zip(outs, refs)) / len(refs)
            rn = sum(float(relmse(a, r)) for a, r in zip(noisy, refs)) / len(refs)
            ro = sum(float(relmse(a, r)) for a, r in zip(outs, refs)) / len(refs)
            energy = sum(float(o.mean()) for o in outs) / sum(float(r.mean()) for r in refs)
            print(f"| {name} | {label} | {pn:.2f} -> {po:.2f} | {rn:.3f} -> {ro:.3f} | {energy:.3f} | "
                  f"{sorted(ms)[len(ms) // 2]:.0f} |", flush=True)
            tiles[label] = outs[-1]
        order = ["noisy", "bilateral", "svgf", "asvgf", "relax", "reference"]
        strip = np.concatenate([tonemap_srgb(tiles[k][0].numpy()) for k in order], 2)
        img = (np.clip(strip.transpose(1, 2, 0), 0, 1) * 255 + 0.5).astype(np.uint8)
        Image.fromarray(img).resize((img.shape[1] * 4, img.shape[0] * 4), Image.NEAREST).save(
            os.path.join(args.figures, f"{name}_frame3.png"))
        # a crop around the sphere and the cube (64x64 frame: x 12..52, y 20..52), 6x nearest
        crop = strip[:, 20:52, :].reshape(3, 32, len(order), 64)[:, :, :, 12:52].reshape(3, 32, -1)
        img = (np.clip(crop.transpose(1, 2, 0), 0, 1) * 255 + 0.5).astype(np.uint8)
        Image.fromarray(img).resize((img.shape[1] * 6, img.shape[0] * 6), Image.NEAREST).save(
            os.path.join(args.figures, f"{name}_crop.png"))
    print("columns of the PNGs: " + " | ".join(order))


def level_costs(args) -> None:
    """ms of one A-SVGF a-trous level, dense vs compacted, by fraction of active pixels (the sparse_below choice)."""
    import torch

    from rtdenoise.denoise.asvgf import Params
    from rtdenoise.denoise.asvgf.adaptive_atrous import dense_masked_level, sparse_level
    from rtdenoise.denoise.common.modulation import demodulate
    from rtdenoise.denoise.synthetic import synthetic_frame

    torch.set_num_threads(args.threads)
    w, h = SIZES[args.sizes.split(",")[0]]
    p = Params()
    demod = demodulate(synthetic_frame(w, h), p.max_radiance, p.albedo_eps)
    var = (demod.illumination.mean(1, keepdim=True) * 0.5) ** 2
    g = torch.Generator().manual_seed(0)
    print(f"| active fraction | dense level ms | compacted level ms | ({w}x{h}, level 2, {args.threads} thread) |")
    print("|---|---|---|---|")
    with torch.no_grad():
        for frac in (0.05, 0.1, 0.2, 0.3, 0.5, 1.0):
            mask = torch.rand(var.shape, generator=g) < frac
            active = torch.nonzero(mask.reshape(-1)).squeeze(1)
            res = []
            for fn in (lambda: dense_masked_level(demod.illumination, var, demod.guide, p, 2, mask),
                       lambda: sparse_level(demod.illumination, var, demod.guide, p, 2, active)):
                fn()
                ts = []
                for _ in range(5):
                    t = time.perf_counter()
                    fn()
                    ts.append((time.perf_counter() - t) * 1e3)
                res.append(sorted(ts)[2])
            print(f"| {frac:.2f} | {res[0]:.1f} | {res[1]:.1f} | |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument("--methods", default="oidn-balanced,bilateral,svgf,asvgf,relax,network-tiny",
                    help="classical methods, oidn-fast|balanced|high, network-tiny|small|base (random weights); "
                         "OIDN first: the ratio column divides by its ms at the same size")
    ap.add_argument("--sizes", default="256x256,1280x720")
    ap.add_argument("--frames", type=int, default=3, help="timed frames per measurement")
    ap.add_argument("--warmup", type=int, default=2, help="untimed frames first (history, compilation)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--compile", action="store_true", help="also measure torch.compile'd steps")
    ap.add_argument("--compile-methods", help="with --compile: only these methods (default: all but OIDN)")
    ap.add_argument("--rows", default="main,tune,levels,contents",
                    help="which groups: main (every method), tune (an SVGF tuning step: 6 frames at 256x256, "
                         "forward + backward vs forward), levels (A-SVGF level counts), contents (scene needs), "
                         "remodulation (supersampled factors on / off), upscale (2x, factors at output vs input size)")
    ap.add_argument("--timeout", type=float, default=1800, help="seconds per measurement")
    ap.add_argument("--json", help="also write the results here")
    ap.add_argument("--figures", help="write the quality table and PNG crops to this folder instead")
    ap.add_argument("--conformance", default=str(Path(__file__).resolve().parents[1] / "tests" / "data" / "conformance"))
    ap.add_argument("--level-costs", action="store_true", help="dense vs compacted cost of one A-SVGF level")
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(worker(json.loads(args.worker))))
    elif args.figures:
        figures(args)
    elif args.level_costs:
        level_costs(args)
    else:
        run_benchmark(args)


if __name__ == "__main__":
    main()
