# The affinity network's energy conservation after its a-trous levels (energy_radius, models/affinity.py
# conserve_energy; docs/MODELS.md "Energy of the learnt kernels"): off (the form it was trained with), r = 16 (the
# default) and r = 32, on both scored splits (val96 and the held-out test split), 1x and 2x, 16 frames. Quality rows
# only.
#   rtdenoise bench configs/bench/energy_radius.yaml --out out/bench_energy_radius
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x1,
            out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x1, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x1, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x1,
            out/data/val96/disocclusion_x2, out/data/val96/light_switch_x1, out/data/val96/light_switch_x2,
            out/data/test/fence_x1, out/data/test/fence_x2, out/data/test/rolling_ball_x1, out/data/test/rolling_ball_x2,
            out/data/test/sky_exterior_x1, out/data/test/sky_exterior_x2, out/data/test/light_corridor_x1,
            out/data/test/light_corridor_x2, out/data/test/glass_shelf_x1, out/data/test/glass_shelf_x2,
            out/data/test/camera_cut_x1, out/data/test/camera_cut_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}, {config: configs/data/test.yaml, out: out/data/test}]
repeats: 1
flip_every: 4
memory: false
frame_pngs: false
methods:
  - {name: affinity-no-energy, method: neural, overrides: {energy_radius: 0}}
  - {name: affinity, method: neural}
  - {name: affinity-r32, method: neural, overrides: {energy_radius: 32}}
