# The held emission of sub-pixel lamps at 2x with and without its clamp (emission_hold_clamp), on the test split's
# corridor of small lights. docs/DENOISERS.md "Emission of sub-pixel emitters at 2x".
#   rtdenoise bench configs/bench/emission_hold.yaml --out out/bench_emission_hold
sequences: [out/data/test/light_corridor_x1, out/data/test/light_corridor_x2]
renders: [{config: configs/data/test.yaml, out: out/data/test}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
live_levels: []
methods:
  - {name: noisy, method: noisy}
  - {name: svgf, method: svgf}
  - {name: svgf-holdfree, method: svgf, overrides: {emission_hold_clamp: false}}
  - {name: affinity, method: neural}
  - {name: affinity-holdfree, method: neural, overrides: {emission_hold_clamp: false}}
