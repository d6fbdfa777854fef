# Phase 5 of the tiny 1x model (the committed models/checkpoints/unet_x1.pt): phase 4's recipe plus four
# more light-switch sequences (configs/data/neural_train_x1_switch.yaml, switches at frames 3-5), so that about a
# quarter of the clips hold a lighting change: phases 1-4 saw one such sequence in 18 and kept a ghost of the old
# light for several frames after a switch (docs/MODELS.md).
# Reproduce: rtdenoise train configs/train/x1_phase5.yaml  (after phase 4; time and machine in docs/MODELS.md)
model: {size: tiny, scale: 1.0, output: kpn}
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1, out/data/neural_train_x1/light_switch_2, out/data/neural_train_x1/light_switch_3, out/data/neural_train_x1/light_switch_4, out/data/neural_train_x1/light_switch_5]
  renders: [{config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}, {config: configs/data/neural_train_x1_switch.yaml, out: out/data/neural_train_x1}]
  clip_frames: 6
  warmup_frames: 2
  crop: 64
  batch: 4
loss: {temporal_weight: 6.0}
optim: {steps: 600, lr: 0.0002, warmup_steps: 20}
run: {out: runs/x1_phase5, init: runs/x1_phase4/model.pt, checkpoint_every: 300, val_every: 100000, log_every: 25, threads: 1}
