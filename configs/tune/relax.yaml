# Tune relax's continuous knobs on the training renders (configs/data/neural_train_x1.yaml: randomised scenes and one
# sequence per family, seeds disjoint from validation), BPTT through 6 frames; validated on configs/data/val96.yaml.
# Reproduce: rtdenoise tune configs/tune/relax.yaml   (wall time and results in docs/TUNING.md)
method: relax
learn: [phi_luminance_diffuse, phi_luminance_specular, lobe_angle_fraction, roughness_fraction, depth_threshold, clamp_sigma_scale, antilag_acceleration, antilag_reset, factor_box_sigma]
data:
  train: [out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003, out/data/neural_train_x1/random_0004, out/data/neural_train_x1/random_0005, out/data/neural_train_x1/random_0006, out/data/neural_train_x1/random_0007, out/data/neural_train_x1/random_0008, out/data/neural_train_x1/random_0009, out/data/neural_train_x1/random_0010, out/data/neural_train_x1/random_0011, out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1]
  val: [out/data/val96/diffuse_box_x1, out/data/val96/glossy_gallery_x1, out/data/val96/mirror_glass_x1, out/data/val96/small_lights_x1, out/data/val96/disocclusion_x1, out/data/val96/light_switch_x1]
  renders:
    - {config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}
    - {config: configs/data/val96.yaml, out: out/data/val96}
  clip_frames: 6
optim: {lr: 0.05, steps: 80}
run: {out: runs/tune_relax, checkpoint_every: 20, log_every: 5, threads: 1}
