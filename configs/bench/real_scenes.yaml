# The real-scene test split (configs/data/real_scenes.yaml: eight of Bitterli's scenes, prepared from files that are
# never committed, docs/DATA.md "Real scenes"; scales 1 and 2, 16 frames at 128x128 output, 512-spp references).
# Testing and model selection only, never tuning. Quality rows only (no memory probe, one timing pass).
sequences: [out/data/real_scenes/cornell-box_x1, out/data/real_scenes/cornell-box_x2, out/data/real_scenes/dining-room_x1, out/data/real_scenes/dining-room_x2, out/data/real_scenes/kitchen_x1, out/data/real_scenes/kitchen_x2, out/data/real_scenes/bathroom2_x1, out/data/real_scenes/bathroom2_x2, out/data/real_scenes/staircase_x1, out/data/real_scenes/staircase_x2, out/data/real_scenes/classroom_x1, out/data/real_scenes/classroom_x2, out/data/real_scenes/glass-of-water_x1, out/data/real_scenes/glass-of-water_x2, out/data/real_scenes/lamp_x1, out/data/real_scenes/lamp_x2]
renders: [{config: configs/data/real_scenes.yaml, out: out/data/real_scenes}]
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
