# The `base` 1x model, phase 2 of 3: 6-frame clips, temporal weight 6, from phase 1.
# Phase 3: configs/train/x1_base_phase3.yaml (shipped). Reproduce: see configs/train/x1_base.yaml.
model: {size: base, scale: 1.0, output: kpn}
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1]
  renders: [{config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}]
  clip_frames: 6
  warmup_frames: 2
  crop: 64
  batch: 4
loss: {temporal_weight: 6.0}
optim: {steps: 500, lr: 0.0003, warmup_steps: 20}
run: {out: runs/x1_base_phase2, init: runs/x1_base/model.pt, checkpoint_every: 300, val_every: 100000, log_every: 25, threads: 1}
