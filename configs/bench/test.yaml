# The held-out test split (configs/data/test.yaml: 6 families never used for training, tuning or model selection,
# scales 1 and 2, 16 frames at 128x128 output, 512-spp references). Report numbers on it; never tune to it.
# Quality rows only (no memory probe, one timing pass): cost is measured on val (configs/bench/val.yaml).
sequences: [out/data/test/fence_x1, out/data/test/fence_x2, out/data/test/rolling_ball_x1,
            out/data/test/rolling_ball_x2, out/data/test/sky_exterior_x1, out/data/test/sky_exterior_x2,
            out/data/test/light_corridor_x1, out/data/test/light_corridor_x2, out/data/test/glass_shelf_x1,
            out/data/test/glass_shelf_x2, out/data/test/camera_cut_x1, out/data/test/camera_cut_x2]
renders: [{config: configs/data/test.yaml, out: out/data/test}]
repeats: 1
flip_every: 4
memory: false
live_levels: [4]
methods:
  - {name: noisy, method: noisy}
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: relax, method: relax}
  - {name: affinity, method: neural}   # the default network (models/checkpoints/affinity.pt), every scale
  - {name: unet-tiny, method: neural, model: unet_x1.pt, scales: [1.0]}   # the U-Net/KPN
  - {name: unet-tiny, method: neural, model: unet_x2.pt, scales: [2.0]}
  - {name: oidn-fast, method: oidn-fast}
  - {name: oidn-balanced, method: oidn-balanced}
