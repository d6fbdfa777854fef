# Peak memory with and without the full pipeline (docs/BENCHMARKS.md, 'Modelling only what the scene needs').
# Reproduce: rtdenoise bench configs/bench/scene_needs_memory.yaml --out out/bench_memory
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/glossy_gallery_x1]
repeats: 1
flip: false
memory: true
frame_pngs: false
live_levels: []
methods:
  - {name: svgf, method: svgf}
  - {name: svgf-full, method: svgf, full_pipeline: true}
  - {name: relax, method: relax}
  - {name: relax-full, method: relax, full_pipeline: true}
