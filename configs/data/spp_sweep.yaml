# The sample-count sweep (docs/DENOISERS.md, "Declared sample count"): four scenes, each rendered at 1, 4, 16 and
# 64 spp against one shared 256-spp reference (spp does not enter the reference, data_gen/render.py reference_key).
# Seeds 700-703: neither the training (0-23) nor the validation (5000) seeds. 8 frames at 96x96, scale 1.
# Chooses the bilateral's `noise_to_bias` knob; 53 s of rendering on the 2 cores (2 shards).
defaults:
  frames: 8
  output_size: [96, 96]
  scale: 1
  reference_spp: 256
  reshade: false
  max_depth: 5
sequences:
  - {name: random_700_spp1, family: random, seed: 700, spp: 1}
  - {name: random_700_spp4, family: random, seed: 700, spp: 4}
  - {name: random_700_spp16, family: random, seed: 700, spp: 16}
  - {name: random_700_spp64, family: random, seed: 700, spp: 64}
  - {name: random_701_spp1, family: random, seed: 701, spp: 1}
  - {name: random_701_spp4, family: random, seed: 701, spp: 4}
  - {name: random_701_spp16, family: random, seed: 701, spp: 16}
  - {name: random_701_spp64, family: random, seed: 701, spp: 64}
  - {name: diffuse_box_702_spp1, family: diffuse_box, seed: 702, spp: 1}
  - {name: diffuse_box_702_spp4, family: diffuse_box, seed: 702, spp: 4}
  - {name: diffuse_box_702_spp16, family: diffuse_box, seed: 702, spp: 16}
  - {name: diffuse_box_702_spp64, family: diffuse_box, seed: 702, spp: 64}
  - {name: glossy_gallery_703_spp1, family: glossy_gallery, seed: 703, spp: 1}
  - {name: glossy_gallery_703_spp4, family: glossy_gallery, seed: 703, spp: 4}
  - {name: glossy_gallery_703_spp16, family: glossy_gallery, seed: 703, spp: 16}
  - {name: glossy_gallery_703_spp64, family: glossy_gallery, seed: 703, spp: 64}
