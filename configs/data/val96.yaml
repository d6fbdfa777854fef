# Validation data (never trained or tuned on): one sequence per family with the parameters of val.yaml, each at
# scale 1 and 2 (the two scales share one reference render). 16 frames (the light switches at frame 8) at 96x96
# output, 256-spp references, reshade and gradient_samples (both A-SVGF gradient sources). About 30 minutes on 2 busy cores; see docs/MODELS.md.
defaults:
  frames: 16
  output_size: [96, 96]
  spp: 1
  reference_spp: 256
  reshade: true
  gradient_samples: true
  max_depth: 5
sequences:
  - {name: diffuse_box_x1, family: diffuse_box, seed: 5000, scale: 1, params: {light: 9.0}}
  - {name: diffuse_box_x2, family: diffuse_box, seed: 5000, scale: 2, params: {light: 9.0}}
  - {name: glossy_gallery_x1, family: glossy_gallery, seed: 5000, scale: 1, params: {roughness: [0.05, 0.25, 0.45], speed: 0.05}}
  - {name: glossy_gallery_x2, family: glossy_gallery, seed: 5000, scale: 2, params: {roughness: [0.05, 0.25, 0.45], speed: 0.05}}
  - {name: mirror_glass_x1, family: mirror_glass, seed: 5000, scale: 1, params: {speed: 0.15}}
  - {name: mirror_glass_x2, family: mirror_glass, seed: 5000, scale: 2, params: {speed: 0.15}}
  - {name: small_lights_x1, family: small_lights, seed: 5000, scale: 1, params: {lights: 3, power: 600.0}}
  - {name: small_lights_x2, family: small_lights, seed: 5000, scale: 2, params: {lights: 3, power: 600.0}}
  - {name: disocclusion_x1, family: disocclusion, seed: 5000, scale: 1, params: {speed: 0.35, tiles: 32.0}}
  - {name: disocclusion_x2, family: disocclusion, seed: 5000, scale: 2, params: {speed: 0.35, tiles: 32.0}}
  - {name: light_switch_x1, family: light_switch, seed: 5000, scale: 1, params: {switch_at: 8}}
  - {name: light_switch_x2, family: light_switch, seed: 5000, scale: 2, params: {switch_at: 8}}
