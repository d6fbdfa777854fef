# Extra light-switch clips for the 1x network's fine-tuning phase 5 (configs/train/x1_phase5.yaml): the one
# light-switch sequence of configs/data/neural_train_x1.yaml was too little to unlearn the history after a switch
# (docs/MODELS.md, light-switch ghost). Same settings as that set; seeds disjoint from val (val96 uses seed 5000).
defaults:
  frames: 8
  output_size: [96, 96]
  spp: 1
  reference_spp: 128
  max_depth: 5
  scale: 1
sequences:
  - {name: light_switch_2, family: light_switch, seed: 2, params: {switch_at: 3}}
  - {name: light_switch_3, family: light_switch, seed: 3, params: {switch_at: 4}}
  - {name: light_switch_4, family: light_switch, seed: 4, params: {switch_at: 5}}
  - {name: light_switch_5, family: light_switch, seed: 5, params: {switch_at: 3, shake: 0.5}}
