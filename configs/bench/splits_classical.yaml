# The classical filters on both scored splits: the rows of configs/bench/splits.yaml that move with the filters' code
# (OIDN and the networks do not). Val (configs/data/val96.yaml, 96x96) and the held-out test split
# (configs/data/test.yaml, 128x128; never used for tuning or model selection), 1x and 2x, 16 frames; quality rows only.
#   rtdenoise bench configs/bench/splits_classical.yaml --out out/bench_splits_classical
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x1,
            out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x1, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x1, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x1,
            out/data/val96/disocclusion_x2, out/data/val96/light_switch_x1, out/data/val96/light_switch_x2,
            out/data/test/fence_x1, out/data/test/fence_x2, out/data/test/rolling_ball_x1, out/data/test/rolling_ball_x2,
            out/data/test/sky_exterior_x1, out/data/test/sky_exterior_x2, out/data/test/light_corridor_x1,
            out/data/test/light_corridor_x2, out/data/test/glass_shelf_x1, out/data/test/glass_shelf_x2,
            out/data/test/camera_cut_x1, out/data/test/camera_cut_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}, {config: configs/data/test.yaml, out: out/data/test}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
methods:
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: relax, method: relax}
  - {name: relax-tuned, method: relax, params: configs/tuned/relax.yaml}
