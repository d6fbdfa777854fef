# Single-setting probes on the 1x validation renders behind the "not adopted" and "does not depend on" statements
# of docs/DENOISERS.md (SVGF's alpha_color on val; what ReLAX's frame-0 deficit on mirror_glass does not move with).
# Reading val for these is reporting, not selection: defaults are chosen on the training renders
# (configs/bench/defaults_sweep.yaml). Reproduce: rtdenoise bench configs/bench/val_probes.yaml --out out/bench_probes
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/glossy_gallery_x1, out/data/val96/mirror_glass_x1,
            out/data/val96/small_lights_x1, out/data/val96/disocclusion_x1, out/data/val96/light_switch_x1]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
repeats: 1
flip: false
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: svgf-alpha0.2, method: svgf, overrides: {alpha_color: 0.2}}
  - {name: relax, method: relax}
  - {name: relax-depth0.03, method: relax, overrides: {depth_threshold: 0.03}}
  - {name: relax-atrous4, method: relax, overrides: {atrous_iterations: 4}}
  - {name: relax-roughfrac1, method: relax, overrides: {roughness_fraction: 1.0}}
  - {name: relax-no-virtual, method: relax, overrides: {virtual_motion: false}}
  - {name: relax-fixstride40, method: relax, overrides: {history_fix_stride: 40.0}}
  - {name: relax-fixstride64, method: relax, overrides: {history_fix_stride: 64.0}}
  - {name: relax-phispec2, method: relax, overrides: {phi_luminance_specular: 2.0}}
  - {name: relax-phispec4, method: relax, overrides: {phi_luminance_specular: 4.0}}
  - {name: relax-lobe0.8, method: relax, overrides: {lobe_angle_fraction: 0.8}}
