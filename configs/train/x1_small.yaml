# The `small` 1x model (158k parameters, 59k MAC/px), phase 1 of 3: 4-frame clips at lr 5e-4.
# The tiny model's lr (2e-3) made this width collapse within 50 steps: the U-Net's activations grew ~10x per
# level, the kernel softmax saturated onto the warped history and every gradient was exactly 0 (docs/MODELS.md
# "The small and base sizes"); 5e-4 trains. Phase 2: configs/train/x1_small_phase2.yaml.
# Reproduce: rtdenoise train configs/train/x1_small.yaml && rtdenoise train configs/train/x1_small_phase2.yaml && rtdenoise train configs/train/x1_small_phase3.yaml
model: {size: small, scale: 1.0, output: kpn}
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1]
  val: [out/data/val96/diffuse_box_x1, out/data/val96/glossy_gallery_x1, out/data/val96/mirror_glass_x1, out/data/val96/small_lights_x1, out/data/val96/disocclusion_x1, out/data/val96/light_switch_x1]
  renders:
    - {config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}
    - {config: configs/data/val96.yaml, out: out/data/val96}
  clip_frames: 4
  warmup_frames: 2
  crop: 64
  batch: 4
  workers: 0
optim: {steps: 1500, lr: 0.0005, warmup_steps: 50}
run: {out: runs/x1_small, checkpoint_every: 250, val_every: 100000, log_every: 25, threads: 1}
