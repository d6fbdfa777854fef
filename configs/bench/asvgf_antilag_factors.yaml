# A-SVGF's lambda restarting the supersampled factors' history (antilag_factors; docs/DENOISERS.md "A lamp that
# changes brightness"): on and off, default and tuned params, on the val renders (1x and 2x, 16 frames; the test
# split has no gradient samples, so lambda and this setting do nothing there). Quality rows only.
#   rtdenoise bench configs/bench/asvgf_antilag_factors.yaml --out out/bench_asvgf_antilag_factors
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x1,
            out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x1, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x1, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x1,
            out/data/val96/disocclusion_x2, out/data/val96/light_switch_x1, out/data/val96/light_switch_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
methods:
  - {name: asvgf, method: asvgf}
  - {name: asvgf-factors-blend, method: asvgf, overrides: {antilag_factors: false}}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: asvgf-tuned-factors-blend, method: asvgf, params: configs/tuned/asvgf.yaml, overrides: {antilag_factors: false}}
