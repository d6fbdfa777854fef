# The smoke sequences, every method: a few minutes on 2 cores. Used by tests and `make demo`.
sequences: [out/data/smoke/smoke_x1, out/data/smoke/smoke_x2]
renders: [{config: configs/data/smoke.yaml, out: out/data/smoke}]
repeats: 1
methods:
  - {name: noisy, method: noisy}
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: svgf-full, method: svgf, full_pipeline: true}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-fixed5, method: asvgf, overrides: {adaptive_levels: false}}
  - {name: relax, method: relax}
  - {name: relax-full, method: relax, full_pipeline: true}   # every path: what 'only what the scene needs' saves
  - {name: svgf+taa, method: svgf, taa: true}   # followed by the engine's TAA pass (docs/DENOISERS.md)
  - {name: neural, method: neural}
  - {name: oidn-fast, method: oidn-fast}
  - {name: oidn-balanced, method: oidn-balanced}
  - {name: oidn-high, method: oidn-high}
live_levels: [2, 3, 4]   # three exported SVGF graphs for the live panel (the full set 1-5: configs/bench/val.yaml)
