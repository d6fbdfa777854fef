# Phase 6 of the tiny 1x model: phase 5's recipe with the emission as a new input (log(1 + emission), zero-initialised
# weights, so training starts from phase 5's exact function). After a light switch the network kept a bright rim
# around the switched-off ceiling panel: it had learnt to brighten pixels next to an emitter (the aliased
# emitter edge of a jittered 1-spp frame against an antialiased reference) and could not see that the emitter was
# off, since a black emitter and a black surface look alike in colour and albedo (docs/MODELS.md).
# Reproduce: rtdenoise train configs/train/x1_phase6.yaml  (after phase 5)
model: {size: tiny, scale: 1.0, output: kpn, inputs: [albedo, normal, depth, motion, jitter, emission]}
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1, out/data/neural_train_x1/light_switch_2, out/data/neural_train_x1/light_switch_3, out/data/neural_train_x1/light_switch_4, out/data/neural_train_x1/light_switch_5]
  renders: [{config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}, {config: configs/data/neural_train_x1_switch.yaml, out: out/data/neural_train_x1}]
  clip_frames: 6
  warmup_frames: 2
  crop: 64
  batch: 4
loss: {temporal_weight: 6.0}
optim: {steps: 800, lr: 0.0003, warmup_steps: 20}
run: {out: runs/x1_phase6, init: runs/x1_phase5/model.pt, checkpoint_every: 300, val_every: 100000, log_every: 25, threads: 1}
