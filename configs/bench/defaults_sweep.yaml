# The settings sweep behind docs/DENOISERS.md "SVGF defaults" and "ReLAX defaults": each variant on 10 training
# sequences (configs/data/neural_train_x1.yaml; the defaults were chosen here, then reported on val).
# Reproduce: rtdenoise bench configs/bench/defaults_sweep.yaml --out out/bench_sweep   (the psnr mean row)
sequences: [out/data/neural_train_x1/diffuse_box_1, out/data/neural_train_x1/glossy_gallery_1, out/data/neural_train_x1/mirror_glass_1, out/data/neural_train_x1/small_lights_1, out/data/neural_train_x1/disocclusion_1, out/data/neural_train_x1/light_switch_1, out/data/neural_train_x1/random_0000, out/data/neural_train_x1/random_0001, out/data/neural_train_x1/random_0002, out/data/neural_train_x1/random_0003]
renders: [{config: configs/data/neural_train_x1.yaml, out: out/data/neural_train_x1}]
repeats: 1
flip: false
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: bilateral, method: bilateral}
  - {name: svgf-falcor, method: svgf, overrides: {"sigma_l": 10.0, "feedback_level": 1, "variance_of_mean": false}}
  - {name: svgf-feedback-1, method: svgf, overrides: {"sigma_l": 10.0, "feedback_level": -1, "variance_of_mean": false}}
  - {name: svgf-feedback-1-vom, method: svgf, overrides: {"sigma_l": 10.0, "feedback_level": -1, "variance_of_mean": true}}
  - {name: svgf-default, method: svgf}
  - {name: svgf-frame-factors, method: svgf, overrides: {"supersample_factors": false}}
  - {name: svgf-levels3, method: svgf, overrides: {"levels": 3}}
  - {name: svgf-levels5, method: svgf, overrides: {"levels": 5}}
  - {name: svgf-alpha0.1, method: svgf, overrides: {"alpha_color": 0.1}}
  - {name: svgf-alpha0.2, method: svgf, overrides: {"alpha_color": 0.2}}
  - {name: svgf-alpha0.3, method: svgf, overrides: {"alpha_color": 0.3}}
  - {name: svgf-alpha0.4, method: svgf, overrides: {"alpha_color": 0.4}}
  - {name: svgf-alpha0.5, method: svgf, overrides: {"alpha_color": 0.5}}
  - {name: asvgf-default, method: asvgf}
  - {name: asvgf-frame-factors, method: asvgf, overrides: {"supersample_factors": false}}
  - {name: asvgf-alpha0.2, method: asvgf, overrides: {"alpha_color": 0.2}}
  - {name: relax-nrd, method: relax, overrides: {"radius_reference_height": 0, "variance_of_mean": false, "prepass_radius_diffuse": 30.0, "prepass_radius_specular": 50.0, "young_spatial_frames": 0}}
  - {name: relax-scaled, method: relax, overrides: {"variance_of_mean": false, "prepass_radius_diffuse": 30.0, "prepass_radius_specular": 50.0, "young_spatial_frames": 0}}
  - {name: relax-default, method: relax}
  - {name: relax-young-off, method: relax, overrides: {"young_spatial_frames": 0}}
  - {name: relax-young-nrd, method: relax, overrides: {"young_spatial_frames": 3}}
  - {name: relax-prepass-nrd, method: relax, overrides: {"prepass_radius_diffuse": 30.0, "prepass_radius_specular": 50.0, "young_spatial_frames": 0}}
  - {name: relax-frame-factors, method: relax, overrides: {"supersample_factors": false}}
  - {name: relax-no-prepass-no-fix, method: relax, overrides: {"history_fix_frames": 0, "prepass_radius_diffuse": 0.0, "prepass_radius_specular": 0.0, "young_spatial_frames": 0}}
