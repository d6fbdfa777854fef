"""Cycles (bpy, CPU) render cost per frame beside Mitsuba's, same machine, same run (prints; not a test).

    .venv/bin/python benchmarks/bench_blender.py [--size 256] [--frames 3] [--reference-spp 64]

Cycles: ``rtdenoise render-blender`` on the demo scene (data_gen/blender_scene.py) at SIZE x SIZE: the input
frame (1 spp, every pass) and the reference (REFERENCE_SPP, box filter) per frame, as Cycles' render calls took
them (scene sync + render + EXR write), and the conversion to format v1 (the rest of the wall time). Mitsuba: the
smoke scene through data_gen's renderer, every buffer and reshade, as benchmarks/bench_render.py measures it, and
its reference at the same spp (its rate per path, measured at 64x64 and scaled per pixel).
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def cpu_seconds() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def cycles(size: int, frames: int, reference_spp: int) -> dict:
    from rtdenoise.data_gen.blender_render import render_blender
    from rtdenoise.data_gen.blender_scene import write_demo_blend

    with tempfile.TemporaryDirectory() as d:
        blend = write_demo_blend(Path(d) / "demo.blend", frames + 1, (size, size))
        render_blender(blend, Path(d) / "warm", frames=(1, 1), reference_spp=0)  # first render: Cycles' start-up
        c0, t0 = cpu_seconds(), time.perf_counter()
        r = render_blender(blend, Path(d) / "seq", frames=(2, frames + 1), spp=1, reference_spp=reference_spp)
        wall, cpu = time.perf_counter() - t0, cpu_seconds() - c0
    n = len(r["input_s"])
    return {"input_s": sum(r["input_s"]) / n, "reference_s": sum(r["reference_s"]) / n,
            "convert_s": (wall - sum(r["input_s"]) - sum(r["reference_s"])) / n, "wall_s": wall / n, "cpu_s": cpu / n}


def mitsuba(size: int, frames: int, reference_spp: int) -> dict:
    from benchmarks.bench_render import frame_rate
    from rtdenoise.data_gen.mitsuba_env import init_mitsuba

    init_mitsuba()
    import mitsuba as mi

    from rtdenoise.data_gen import render, scenes

    fps = frame_rate(mi.variant(), size, frames)
    src, ref_size = scenes.make_scene("smoke"), 64
    st = render.RenderSettings(frames=2, output_size=(ref_size, ref_size), spp=1, reference_spp=reference_spp)
    ctx, cam = render.FrameContext(src, 1), render.camera_at(src, 1)
    render.render_reference(ctx, cam, st.output_size, reference_spp, 1, st.tracer)  # warm-up
    t0 = time.perf_counter()
    render.render_reference(ctx, cam, st.output_size, reference_spp, 2, st.tracer)
    ref = (time.perf_counter() - t0) * (size * size) / (ref_size * ref_size)
    return {"variant": mi.variant(), "input_s": 1 / fps, "reference_s": ref}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--reference-spp", type=int, default=64)
    a = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.1f}, {os.cpu_count()} cores; {a.size}x{a.size}, 1 spp, "
          f"references at {a.reference_spp} spp")
    c = cycles(a.size, a.frames, a.reference_spp)
    print(f"cycles : input {c['input_s']:.3f} s/frame, reference {c['reference_s']:.2f} s/frame, conversion to "
          f"format v1 {c['convert_s']:.3f} s/frame; wall {c['wall_s']:.2f} s/frame, CPU {c['cpu_s']:.2f} s/frame")
    m = mitsuba(a.size, a.frames, a.reference_spp)
    print(f"mitsuba ({m['variant']}): input {m['input_s']:.3f} s/frame (every buffer + reshade), reference "
          f"{m['reference_s']:.2f} s/frame (scaled from 64x64)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
