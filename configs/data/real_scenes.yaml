# Real-scene TEST split: testing and model selection only, never training or tuning. Eight of Benedikt Bitterli's
# scenes (Mitsuba XML, prepared by `python -m rtdenoise.data_gen.prepare_scenes`; files under data/scenes/bitterli/,
# never committed; see docs/DATA.md "Real scenes"), each at scale 1 and 2 (the two share one reference render). The
# camera starts at each scene's own sensor and orbits 0.5 degrees per frame about the point it looks at while it
# dollies 1% of that distance per frame towards it (0.5-1 input pixels per frame). 16 frames at 128x128 output,
# 1 spp, 512-spp references, reshade for A-SVGF. Estimated 45-60 min on 2 free cores, 1-2 h on 2 busy shared ones
# (docs/DATA.md); run from the repository root; --shard i/n to spread it.
defaults:
  family: xml
  frames: 16
  output_size: [128, 128]
  spp: 1
  reference_spp: 512
  reshade: true
sequences:
  - {name: cornell-box_x1, scale: 1, scene_file: data/scenes/bitterli/cornell-box/scene.xml, max_depth: 5, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: cornell-box_x2, scale: 2, scene_file: data/scenes/bitterli/cornell-box/scene.xml, max_depth: 5, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: dining-room_x1, scale: 1, scene_file: data/scenes/bitterli/dining-room/scene.xml, max_depth: 7, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: dining-room_x2, scale: 2, scene_file: data/scenes/bitterli/dining-room/scene.xml, max_depth: 7, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: kitchen_x1, scale: 1, scene_file: data/scenes/bitterli/kitchen/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: kitchen_x2, scale: 2, scene_file: data/scenes/bitterli/kitchen/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: bathroom2_x1, scale: 1, scene_file: data/scenes/bitterli/bathroom2/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: bathroom2_x2, scale: 2, scene_file: data/scenes/bitterli/bathroom2/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: staircase_x1, scale: 1, scene_file: data/scenes/bitterli/staircase/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: staircase_x2, scale: 2, scene_file: data/scenes/bitterli/staircase/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: classroom_x1, scale: 1, scene_file: data/scenes/bitterli/classroom/scene.xml, max_depth: 7, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: classroom_x2, scale: 2, scene_file: data/scenes/bitterli/classroom/scene.xml, max_depth: 7, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: glass-of-water_x1, scale: 1, scene_file: data/scenes/bitterli/glass-of-water/scene.xml, max_depth: 8, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: glass-of-water_x2, scale: 2, scene_file: data/scenes/bitterli/glass-of-water/scene.xml, max_depth: 8, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: lamp_x1, scale: 1, scene_file: data/scenes/bitterli/lamp/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: lamp_x2, scale: 2, scene_file: data/scenes/bitterli/lamp/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
