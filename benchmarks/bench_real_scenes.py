"""Per-scene render cost of the real-scene split (configs/data/real_scenes.yaml) for docs/DATA.md (prints; not a
test; needs the prepared scene files, docs/DATA.md "Real scenes").

    .venv/bin/python benchmarks/bench_real_scenes.py [--config configs/data/real_scenes.yaml] [--only NAME ...]

Per sequence of the config: scene load; one input frame (G-buffers + noisy colour + motion + reshade, no
reference) at its input size, after two warm-up frames; reference paths/s (x1 only) from one reference pass at
the output size and PROBE_SPP; and the estimated time of the whole config: every sequence's input frames plus one
reference per shared (x1, x2) pair at the config's reference_spp. Each time is printed as wall seconds and as this
process's CPU seconds (`time.process_time`, all threads): on shared cores the wall time says how busy the machine
was, the CPU time what the render costs; the estimate uses the CPU time over the cores drjit runs on (--cores).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rtdenoise.data_gen.mitsuba_env import init_mitsuba  # noqa: E402

PROBE_SPP = 64  # one ~1 M-path launch at 128x128, as the reference batches; the rate is per path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", type=Path, default=Path("configs/data/real_scenes.yaml"))
    p.add_argument("--only", nargs="*", default=None)
    p.add_argument("--cores", type=int, default=2, help="cores the full render will have")
    a = p.parse_args(argv)
    init_mitsuba()
    from rtdenoise.data_gen import render
    from rtdenoise.data_gen.config import load_config

    cfg = load_config(a.config)
    seqs = [s for s in cfg.sequences if a.only is None or s.name.rsplit("_x", 1)[0] in a.only]
    total = 0.0
    print(f"{'sequence':<20} {'load s':>7} {'frame s (cpu)':>14} {'ref Mpaths/s (cpu)':>19} {'est. min':>9}")
    for s in seqs:
        t0 = time.perf_counter()
        job = s.job()
        load = time.perf_counter() - t0
        st = job.settings
        # warm-up: kernel compilation. drjit compiles the tracer's kernel twice (the first two launches after a
        # scene load differ), so two frames (four launches) before the timed one
        for t in (1, 2):
            render.render_frame(job.source, t, st, with_reference=False)
        c0, t0 = time.process_time(), time.perf_counter()
        render.render_frame(job.source, 3, st, with_reference=False)
        frame, frame_cpu = time.perf_counter() - t0, time.process_time() - c0
        seconds = st.frames * frame_cpu / a.cores
        rate = rate_cpu = float("nan")
        if s.scale == 1 and st.reference_spp > 0:  # x2 shares the x1 reference
            ctx = render.FrameContext(job.source, 0)
            cam = render.camera_at(job.source, 0)
            for seed in (1, 2):  # warm-up, as above
                render.render_reference(ctx, cam, (16, 16), 4, seed, st.tracer)
            c0, t0 = time.process_time(), time.perf_counter()
            render.render_reference(ctx, cam, st.output_size, PROBE_SPP, 1, st.tracer)
            paths = st.output_size[0] * st.output_size[1] * PROBE_SPP
            rate, rate_cpu = paths / (time.perf_counter() - t0), paths / (time.process_time() - c0)
            seconds += st.frames * st.output_size[0] * st.output_size[1] * st.reference_spp / rate_cpu / a.cores
        total += seconds
        print(f"{s.name:<20} {load:7.2f} {frame:6.2f} ({frame_cpu:5.2f}) {rate / 1e6:9.3f} ({rate_cpu / 1e6:6.3f}) "
              f"{seconds / 60:9.1f}", flush=True)
    print(f"estimated total: {total / 3600:.2f} h for {len(seqs)} sequences")
    return 0


if __name__ == "__main__":
    sys.exit(main())
