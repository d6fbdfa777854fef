# Third phase of the default 1x model: starts from runs/x1_phase2/model.pt with temporal weight 3 and 6-frame
# clips (phase 2 left the mean temporal error 7% above SVGF; docs/MODELS.md).
# Reproduce: rtdenoise train configs/train/x1.yaml, then x1_phase2.yaml, then this file.
model: {size: tiny, scale: 1.0, output: kpn}
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1]
  renders: [{config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}]
  clip_frames: 6
  warmup_frames: 2
  crop: 64
  batch: 4
loss: {temporal_weight: 3.0}
optim: {steps: 1200, lr: 0.0005, warmup_steps: 20}
run: {out: runs/x1_phase3, init: runs/x1_phase2/model.pt, checkpoint_every: 300, log_every: 25, threads: 1}
