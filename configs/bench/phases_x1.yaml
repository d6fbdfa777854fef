# The tiny 1x network after phases 4, 5 and 6 (docs/MODELS.md "The light switch: phases 5 and 6") on the 1x val
# renders, with A-SVGF for comparison. The run folders come from the training commands in configs/train/x1*.yaml
# (runs/ is not committed). Reproduce: rtdenoise bench configs/bench/phases_x1.yaml --out out/bench_phases
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/glossy_gallery_x1, out/data/val96/mirror_glass_x1,
            out/data/val96/small_lights_x1, out/data/val96/disocclusion_x1, out/data/val96/light_switch_x1]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
repeats: 1
flip: false
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: asvgf, method: asvgf}
  - {name: phase4, method: neural, model: runs/x1_phase4/model.pt}
  - {name: phase5, method: neural, model: runs/x1_phase5/model.pt}
  - {name: phase6, method: neural, model: runs/x1_phase6/model.pt}
