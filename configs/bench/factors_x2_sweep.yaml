# Upscaled remodulation (docs/DENOISERS.md "Supersampled remodulation factors", upscaling): the factors accumulated
# at output size (TAAU-style, the default) vs at input size then bicubic, vs this frame's factors, on the 18 2x
# training sequences (configs/data/neural_train_x2.yaml: 48x48 -> 96x96, 8 frames). The choice was made here,
# then reported on val. Reproduce: rtdenoise bench configs/bench/factors_x2_sweep.yaml --out out/bench_x2_sweep
sequences: [out/data/neural_train_x2/diffuse_box_1, out/data/neural_train_x2/disocclusion_1, out/data/neural_train_x2/glossy_gallery_1, out/data/neural_train_x2/light_switch_1, out/data/neural_train_x2/mirror_glass_1, out/data/neural_train_x2/small_lights_1, out/data/neural_train_x2/random_0000, out/data/neural_train_x2/random_0001, out/data/neural_train_x2/random_0002, out/data/neural_train_x2/random_0003, out/data/neural_train_x2/random_0004, out/data/neural_train_x2/random_0005, out/data/neural_train_x2/random_0006, out/data/neural_train_x2/random_0007, out/data/neural_train_x2/random_0008, out/data/neural_train_x2/random_0009, out/data/neural_train_x2/random_0010, out/data/neural_train_x2/random_0011]
renders: [{config: configs/data/neural_train_x2.yaml, out: out/data/neural_train_x2}]
repeats: 1
flip: false
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: svgf-input-factors, method: svgf, overrides: {factors_at_output: false}}
  - {name: svgf-frame-factors, method: svgf, overrides: {supersample_factors: false}}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-input-factors, method: asvgf, overrides: {factors_at_output: false}}
  - {name: asvgf-frame-factors, method: asvgf, overrides: {supersample_factors: false}}
  - {name: relax, method: relax}
  - {name: relax-input-factors, method: relax, overrides: {factors_at_output: false}}
  - {name: relax-frame-factors, method: relax, overrides: {supersample_factors: false}}
