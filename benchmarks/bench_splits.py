"""Render cost per frame of the split configs (docs/DATA.md, data card): input pass (G-buffers, noisy colour,
split, motion, reshade) and the reference, at 128x128, llvm_ad_rgb, through render_frame.

    .venv/bin/python benchmarks/bench_splits.py            # every held-out family and 4 random_v2 seeds

Frames 1 and 2 of each sequence (frame 0 has no reshade pass); the reference of frame 1. Seconds, wall clock.
"""

from __future__ import annotations

import time

from rtdenoise.data_gen.mitsuba_env import init_mitsuba


def main() -> None:
    init_mitsuba()
    from rtdenoise.data_gen.render import FrameContext, camera_at, render_frame, render_reference
    from rtdenoise.data_gen.scenes import make_scene
    from rtdenoise.data_gen.settings import RenderSettings, TracerParams

    cases = [(f, 9000 + i, 512) for i, f in enumerate(["fence", "rolling_ball", "sky_exterior", "light_corridor",
                                                          "glass_shelf", "camera_cut"])]
    cases += [("random_v2", s, 256) for s in (20000, 20002, 20004, 20007)]
    print(f"{'scene':<16} {'seed':>6} {'input s/frame':>14} {'ref spp':>8} {'reference s':>12} {'Mpaths/s':>9}")
    for family, seed, spp in cases:
        scene = make_scene(family, seed)
        st = RenderSettings(frames=3, output_size=(128, 128), reference_spp=spp, reshade=True, seed=seed,
                            tracer=TracerParams(5, 5))
        render_frame(scene, 0, st, with_reference=False)
        t0 = time.perf_counter()
        for t in (1, 2):
            render_frame(scene, t, st, with_reference=False)
        inp = (time.perf_counter() - t0) / 2
        ctx = FrameContext(scene, 1)
        t0 = time.perf_counter()
        render_reference(ctx, camera_at(scene, 1), st.output_size, spp, st.frame_seed(1) ^ 0x5EED0000, st.tracer)
        ref = time.perf_counter() - t0
        print(f"{family:<16} {seed:>6} {inp:>14.2f} {spp:>8} {ref:>12.1f} {128 * 128 * spp / ref / 1e6:>9.2f}", flush=True)


if __name__ == "__main__":
    main()
