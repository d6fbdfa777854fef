# Upscaling, the light of the illumination times the factors accumulated at output size kept to that of the
# illumination times this frame's factors over 65x65 windows (factor_energy_radius, docs/DENOISERS.md "Energy of
# the factors at output size"): on (32, the default) and off for SVGF, A-SVGF tuned, ReLAX and the affinity network,
# on the x2 sequences of both scored splits (val96, the held-out test split) and of the real-scene split (docs/DATA.md
# "Real scenes": its files are never committed), 16 frames. Quality rows only.
#   rtdenoise bench configs/bench/factor_energy.yaml --out out/bench_factor_energy
sequences: [out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x2, out/data/val96/disocclusion_x2, out/data/val96/light_switch_x2,
            out/data/test/fence_x2, out/data/test/rolling_ball_x2, out/data/test/sky_exterior_x2,
            out/data/test/light_corridor_x2, out/data/test/glass_shelf_x2, out/data/test/camera_cut_x2,
            out/data/real_scenes/cornell-box_x2, out/data/real_scenes/dining-room_x2, out/data/real_scenes/kitchen_x2,
            out/data/real_scenes/bathroom2_x2, out/data/real_scenes/staircase_x2, out/data/real_scenes/classroom_x2,
            out/data/real_scenes/glass-of-water_x2, out/data/real_scenes/lamp_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}, {config: configs/data/test.yaml, out: out/data/test},
          {config: configs/data/real_scenes.yaml, out: out/data/real_scenes}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
methods:
  - {name: svgf, method: svgf}
  - {name: svgf-no-factor-energy, method: svgf, overrides: {factor_energy_radius: 0}}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: asvgf-tuned-no-factor-energy, method: asvgf, params: configs/tuned/asvgf.yaml, overrides: {factor_energy_radius: 0}}
  - {name: relax, method: relax}
  - {name: relax-no-factor-energy, method: relax, overrides: {factor_energy_radius: 0}}
  - {name: affinity, method: neural}
  - {name: affinity-no-factor-energy, method: neural, overrides: {factor_energy_radius: 0}}
