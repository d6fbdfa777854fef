# Upscaling, the emission's history restarting where the emission itself changed (emission_restart; docs/DENOISERS.md
# "A lamp that switches on at 2x"): on (the default) and off for SVGF, A-SVGF, ReLAX and the affinity network, on the
# x2 sequences of both scored splits (val96 and the held-out test split, 16 frames; x1 does not take this path).
# Quality rows only.
#   rtdenoise bench configs/bench/emission_restart.yaml --out out/bench_emission_restart
sequences: [out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x2, out/data/val96/disocclusion_x2, out/data/val96/light_switch_x2,
            out/data/test/fence_x2, out/data/test/rolling_ball_x2, out/data/test/sky_exterior_x2,
            out/data/test/light_corridor_x2, out/data/test/glass_shelf_x2, out/data/test/camera_cut_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}, {config: configs/data/test.yaml, out: out/data/test}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
methods:
  - {name: svgf, method: svgf}
  - {name: svgf-no-restart, method: svgf, overrides: {emission_restart: false}}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-no-restart, method: asvgf, overrides: {emission_restart: false}}
  - {name: relax, method: relax}
  - {name: relax-no-restart, method: relax, overrides: {emission_restart: false}}
  - {name: affinity, method: neural}
  - {name: affinity-no-restart, method: neural, overrides: {emission_restart: false}}
