# The `small` 1x model, phase 3 of 3 (about 50 min here): the tiny model's phase-5 data (the four extra
# light-switch sequences included), 6-frame clips, temporal weight 6, from phase 2. Shipped as
# models/checkpoints/small_x1.pt. Reproduce: configs/train/x1_small.yaml, then _phase2, then this file.
model: {size: small, scale: 1.0, output: kpn}
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1, out/data/neural_train_x1/light_switch_2, out/data/neural_train_x1/light_switch_3, out/data/neural_train_x1/light_switch_4, out/data/neural_train_x1/light_switch_5]
  renders: [{config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}, {config: configs/data/neural_train_x1_switch.yaml, out: out/data/neural_train_x1}]
  clip_frames: 6
  warmup_frames: 2
  crop: 64
  batch: 4
loss: {temporal_weight: 6.0}
optim: {steps: 2400, lr: 0.0003, warmup_steps: 20}
run: {out: runs/x1_small_phase3, init: runs/x1_small_phase2/model.pt, checkpoint_every: 300, val_every: 100000, log_every: 25, threads: 1}
