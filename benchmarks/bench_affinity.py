"""ms/frame of the affinity filter network beside A-SVGF and SVGF in one process, interleaved frame by frame (a
load change on a shared machine hits all three): 1 torch thread, eager, the same synthetic frames
(denoise.synthetic, timing only), median over the timed frames after warm-up frames.

    python benchmarks/bench_affinity.py                       # 1280x720, scale 1
    python benchmarks/bench_affinity.py --size 640x360 --scale 2
"""

from __future__ import annotations

import argparse
import json
import statistics
import time


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--size", default="1280x720")
    p.add_argument("--scale", type=int, default=1)
    p.add_argument("--frames", type=int, default=3)
    p.add_argument("--warmup", type=int, default=2)
    p.add_argument("--model", default=None, help="an affinity model file (default: untrained, same cost)")
    args = p.parse_args()
    import torch

    from rtdenoise.denoise import method as method_module
    from rtdenoise.denoise.synthetic import synthetic_frame
    from rtdenoise.models.affinity import AffinityDenoiser, macs_per_output_pixel
    from rtdenoise.models.config import AffinityConfig
    from rtdenoise.models.infer import load_model

    torch.set_num_threads(1)
    w, h = (int(v) for v in args.size.split("x"))
    frames = [synthetic_frame(w, h, i) for i in range(args.warmup + args.frames)]
    if args.scale != 1:
        for f in frames:
            f.extras["output_size"] = (w * args.scale, h * args.scale)
    net = (load_model(args.model) if args.model else AffinityDenoiser(AffinityConfig())).eval()
    steps = {}
    for name in ("affinity", "asvgf", "svgf"):
        if name == "affinity":
            steps[name] = lambda f, s: net(f, s)  # noqa: E731
        else:
            impl = method_module(name)
            params = impl.Params()
            steps[name] = lambda f, s, impl=impl, params=params: impl.step(f, s, params)  # noqa: E731
    # interleaved frame by frame, so a change in the shared machine's load hits every method alike
    states, times = dict.fromkeys(steps), {n: [] for n in steps}
    with torch.no_grad():
        for i, f in enumerate(frames):
            for name, step in steps.items():
                t0 = time.perf_counter()
                _, states[name] = step(f, states[name])
                if i >= args.warmup:
                    times[name].append((time.perf_counter() - t0) * 1e3)
    rows = {n: round(statistics.median(t), 1) for n, t in times.items()}
    rows["affinity_over_asvgf"] = round(rows["affinity"] / rows["asvgf"], 2)
    macs = macs_per_output_pixel(net, (64, 64), float(args.scale))
    print(json.dumps({"size": args.size, "scale": args.scale, "threads": 1, "ms_per_frame": rows,
                      "affinity_macs_per_output_pixel": {k: round(v) for k, v in macs.items()}}))


if __name__ == "__main__":
    main()
