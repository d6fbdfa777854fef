# A-SVGF's two temporal-gradient sources side by side on the val renders (configs/data/val96.yaml carries both):
# the forward-projected `gradient_samples` (forward_gradients, the default) and the whole-frame `reshade`.
# docs/DENOISERS.md "A-SVGF gradients from forward-projected samples".
#   rtdenoise bench configs/bench/asvgf_gradients.yaml --out out/bench_asvgf_gradients
#   python benchmarks/switch_recovery.py out/bench_asvgf_gradients/results.json
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x1,
            out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x1, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x1, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x1,
            out/data/val96/disocclusion_x2, out/data/val96/light_switch_x1, out/data/val96/light_switch_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: svgf, method: svgf}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-reshade, method: asvgf, overrides: {forward_gradients: false}}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: asvgf-tuned-reshade, method: asvgf, params: configs/tuned/asvgf.yaml, overrides: {forward_gradients: false}}
