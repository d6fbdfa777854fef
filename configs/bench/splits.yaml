# The network against the filters and OIDN on both scored splits in one run: val (configs/data/val96.yaml, the six
# val families, 96x96) and test (configs/data/test.yaml, six held-out families, 128x128), 1x and 2x, 16 frames.
# Neither split is trained on; test is never used for tuning or model selection. Quality rows only (no memory probe,
# one timing pass); cost at 1280x720 comes from benchmarks/bench_affinity.py.
#   rtdenoise bench configs/bench/splits.yaml --out out/bench_splits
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
  - {name: svgf, method: svgf}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: relax, method: relax}
  - {name: oidn-balanced, method: oidn-balanced}
  - {name: affinity, method: neural}   # the default network (models/checkpoints/affinity.pt), every scale
  - {name: unet-tiny, method: neural, model: unet_x1.pt, scales: [1.0]}   # the U-Net/KPN
  - {name: unet-tiny, method: neural, model: unet_x2.pt, scales: [2.0]}
