# The committed default 2x model (models/checkpoints/unet_x2.pt): tiny size, trained on
# configs/data/neural_train_x2.yaml, validated on configs/data/val96.yaml (rendered on first use).
# Reproduce: rtdenoise train configs/train/x2.yaml   (time and machine in docs/MODELS.md)
model: {size: tiny, scale: 2.0, output: kpn}
data:
  train: [out/data/neural_train_x2/random_0000, out/data/neural_train_x2/random_0001, out/data/neural_train_x2/random_0002, out/data/neural_train_x2/random_0003, out/data/neural_train_x2/random_0004, out/data/neural_train_x2/random_0005, out/data/neural_train_x2/random_0006, out/data/neural_train_x2/random_0007, out/data/neural_train_x2/random_0008, out/data/neural_train_x2/random_0009, out/data/neural_train_x2/random_0010, out/data/neural_train_x2/random_0011, out/data/neural_train_x2/diffuse_box_1, out/data/neural_train_x2/glossy_gallery_1, out/data/neural_train_x2/mirror_glass_1, out/data/neural_train_x2/small_lights_1, out/data/neural_train_x2/disocclusion_1, out/data/neural_train_x2/light_switch_1]
  val: [out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x2, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x2, out/data/val96/light_switch_x2]
  renders:
    - {config: configs/data/neural_train_x2.yaml, out: out/data/neural_train_x2}
    - {config: configs/data/val96.yaml, out: out/data/val96}
  clip_frames: 4
  warmup_frames: 2
  crop: 64
  batch: 4
  workers: 0
optim: {steps: 1500, lr: 0.002, warmup_steps: 50}
run: {out: runs/x2, checkpoint_every: 250, val_every: 500, log_every: 25, threads: 1}
