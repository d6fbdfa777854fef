# Training data: 18 clips of the randomised generator random_v2 (data_gen/scenes_random_v2.py), 216 frames at
# 128x128 output in 8-, 12- and 16-frame clips, every scale of rtdenoise.sequence.SCALES equally often,
# 256-spp references, reshade. Seeds 30000-30017: disjoint from val (5000+), test (9000+) and every other config.
# Each clip has its own scene and one scale (no shared references: variety over reuse). Render it sharded:
#   rtdenoise render configs/data/train_random_small.yaml --out data/train_random_small --shard i/n   (cost: docs/DATA.md, data card)
defaults:
  family: random_v2
  output_size: [128, 128]
  spp: 1
  reference_spp: 256
  reshade: true
  max_depth: 5
sequences:
  - {name: rv2_30000, seed: 30000, frames: 8, scale: 1}
  - {name: rv2_30001, seed: 30001, frames: 12, scale: 1}
  - {name: rv2_30002, seed: 30002, frames: 16, scale: 1}
  - {name: rv2_30003, seed: 30003, frames: 8, scale: 1.3}
  - {name: rv2_30004, seed: 30004, frames: 12, scale: 1.3}
  - {name: rv2_30005, seed: 30005, frames: 16, scale: 1.3}
  - {name: rv2_30006, seed: 30006, frames: 8, scale: 1.5}
  - {name: rv2_30007, seed: 30007, frames: 12, scale: 1.5}
  - {name: rv2_30008, seed: 30008, frames: 16, scale: 1.5}
  - {name: rv2_30009, seed: 30009, frames: 8, scale: 1.7}
  - {name: rv2_30010, seed: 30010, frames: 12, scale: 1.7}
  - {name: rv2_30011, seed: 30011, frames: 16, scale: 1.7}
  - {name: rv2_30012, seed: 30012, frames: 8, scale: 2}
  - {name: rv2_30013, seed: 30013, frames: 12, scale: 2}
  - {name: rv2_30014, seed: 30014, frames: 16, scale: 2}
  - {name: rv2_30015, seed: 30015, frames: 8, scale: 3}
  - {name: rv2_30016, seed: 30016, frames: 12, scale: 3}
  - {name: rv2_30017, seed: 30017, frames: 16, scale: 3}
