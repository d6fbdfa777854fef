# Is what the cross-bilateral removes from a converged render noise? Two scenes of configs/data/spp_sweep.yaml,
# 2 frames, inputs at 64, 256 and 1024 spp against a 4096-spp reference (docs/DENOISERS.md, "Declared sample
# count"). 89 s of rendering on the 2 cores (2 shards).
defaults:
  frames: 2
  output_size: [96, 96]
  scale: 1
  reference_spp: 4096
  reshade: false
  max_depth: 5
sequences:
  - {name: random_700_spp64, family: random, seed: 700, spp: 64}
  - {name: random_700_spp256, family: random, seed: 700, spp: 256}
  - {name: random_700_spp1024, family: random, seed: 700, spp: 1024}
  - {name: diffuse_box_702_spp64, family: diffuse_box, seed: 702, spp: 64}
  - {name: diffuse_box_702_spp256, family: diffuse_box, seed: 702, spp: 256}
  - {name: diffuse_box_702_spp1024, family: diffuse_box, seed: 702, spp: 1024}
