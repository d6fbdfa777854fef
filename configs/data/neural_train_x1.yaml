# Training data of the 1x network (docs/MODELS.md, data budget): 12 randomised scenes + one sequence per
# family, 8 frames at 96x96 output, 128-spp references (noisy targets are unbiased for L1 in expectation;
# the reference cost dominates, so many cheap frames beat few clean ones). Seeds disjoint from val_x*.yaml.
# gradient_samples: A-SVGF's temporal gradients, so `rtdenoise tune configs/tune/asvgf.yaml` reaches its antilag knobs.
defaults:
  gradient_samples: true
  frames: 8
  output_size: [96, 96]
  spp: 1
  reference_spp: 128
  max_depth: 5
  scale: 1
sequences:
  - {name: random_0000, family: random, seed: 100}
  - {name: random_0001, family: random, seed: 101}
  - {name: random_0002, family: random, seed: 102}
  - {name: random_0003, family: random, seed: 103}
  - {name: random_0004, family: random, seed: 104}
  - {name: random_0005, family: random, seed: 105}
  - {name: random_0006, family: random, seed: 106}
  - {name: random_0007, family: random, seed: 107}
  - {name: random_0008, family: random, seed: 108}
  - {name: random_0009, family: random, seed: 109}
  - {name: random_0010, family: random, seed: 110}
  - {name: random_0011, family: random, seed: 111}
  - {name: diffuse_box_1, family: diffuse_box, seed: 1}
  - {name: glossy_gallery_1, family: glossy_gallery, seed: 1}
  - {name: mirror_glass_1, family: mirror_glass, seed: 1}
  - {name: small_lights_1, family: small_lights, seed: 1}
  - {name: disocclusion_1, family: disocclusion, seed: 1}
  - {name: light_switch_1, family: light_switch, seed: 1}
