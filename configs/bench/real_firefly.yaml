# The filters on the sparse-lit real scenes with the firefly clamp off (ratio 1e6; docs/DENOISERS.md "Firefly clamp"),
# beside configs/bench/real_scenes.yaml's default rows: what the clamp costs where light arrives as sparse samples.
#   rtdenoise bench configs/bench/real_firefly.yaml --out out/bench_real_firefly
sequences: [out/data/real_scenes/dining-room_x1, out/data/real_scenes/dining-room_x2, out/data/real_scenes/classroom_x1,
            out/data/real_scenes/classroom_x2, out/data/real_scenes/kitchen_x1]
renders: [{config: configs/data/real_scenes.yaml, out: out/data/real_scenes}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: svgf-ratio1e6, method: svgf, overrides: {firefly_ratio: 1000000.0}}
  - {name: asvgf-tuned-ratio1e6, method: asvgf, params: configs/tuned/asvgf.yaml, overrides: {firefly_ratio: 1000000.0}}
  - {name: relax-ratio1e6, method: relax, overrides: {firefly_ratio: 1000000.0}}
  - {name: bilateral-ratio1e6, method: bilateral, overrides: {firefly_ratio: 1000000.0}}
