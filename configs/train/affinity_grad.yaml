# Fourth phase of the affinity network: the committed three-phase model (affinity.yaml, affinity_phase2.yaml,
# affinity_phase3.yaml) with gradient_input switched on (A-SVGF's temporal gradients from ``reshade``: lambda drops
# the history where the shading changed and is a new U-Net input, starting with zero weights), 400 steps from
# lr 3e-4. Reproduce: the three earlier runs, then rtdenoise train configs/train/affinity_grad.yaml
model: {arch: affinity, width: 16, levels: 5, taps: 5, feature_dims: 8, gradient_input: true}
data:
  train: [out/data/train_random_small/rv2_30000, out/data/train_random_small/rv2_30001, out/data/train_random_small/rv2_30002, out/data/train_random_small/rv2_30003, out/data/train_random_small/rv2_30004, out/data/train_random_small/rv2_30005, out/data/train_random_small/rv2_30006, out/data/train_random_small/rv2_30007, out/data/train_random_small/rv2_30008, out/data/train_random_small/rv2_30009, out/data/train_random_small/rv2_30010, out/data/train_random_small/rv2_30011, out/data/train_random_small/rv2_30012, out/data/train_random_small/rv2_30013, out/data/train_random_small/rv2_30014, out/data/train_random_small/rv2_30015, out/data/train_random_small/rv2_30016, out/data/train_random_small/rv2_30017]
  val: [out/data/val96/diffuse_box_x1, out/data/val96/disocclusion_x1, out/data/val96/glossy_gallery_x1, out/data/val96/mirror_glass_x1, out/data/val96/small_lights_x1, out/data/val96/light_switch_x1, out/data/val96/small_lights_x2, out/data/val96/light_switch_x2]
  test: [out/data/test/fence_x1, out/data/test/rolling_ball_x1, out/data/test/sky_exterior_x1, out/data/test/light_corridor_x1, out/data/test/glass_shelf_x1, out/data/test/camera_cut_x1]
  renders:
    - {config: configs/data/train_random_small.yaml, out: out/data/train_random_small}
    - {config: configs/data/val96.yaml, out: out/data/val96}
    - {config: configs/data/test.yaml, out: out/data/test}
  clip_frames: 4
  warmup_frames: 3
  crop: 64
  batch: 3
  workers: 0
# no perceptual term: its FLIP costs more than the model on 2 cores
loss: {perceptual_weight: 0.0, energy_weight: 1.0}
optim: {steps: 400, lr: 0.0003, warmup_steps: 20, grad_clip: 1.0}
run: {out: runs/affinity_grad, init: models/checkpoints/affinity.pt, checkpoint_every: 100, val_every: 200, log_every: 10, threads: 1, tensorboard: true}
