# Preview of the real-scene test split (configs/data/real_scenes.yaml): the same scenes and camera paths, 4 frames
# at 64x64, scale 1, 32-spp references. For contact sheets and a look before the full render; testing and model
# selection only, never training or tuning. Scene files: data/scenes/bitterli/<name>/ (docs/DATA.md); run from the
# repository root.
defaults:
  family: xml
  frames: 4
  output_size: [64, 64]
  scale: 1
  spp: 1
  reference_spp: 32
  reshade: true
sequences:
  - {name: cornell-box, scene_file: data/scenes/bitterli/cornell-box/scene.xml, max_depth: 5, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: dining-room, scene_file: data/scenes/bitterli/dining-room/scene.xml, max_depth: 7, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: kitchen, scene_file: data/scenes/bitterli/kitchen/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: bathroom2, scene_file: data/scenes/bitterli/bathroom2/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: staircase, scene_file: data/scenes/bitterli/staircase/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: classroom, scene_file: data/scenes/bitterli/classroom/scene.xml, max_depth: 7, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
  - {name: glass-of-water, scene_file: data/scenes/bitterli/glass-of-water/scene.xml, max_depth: 8, camera: {from_scene: true, orbit: 0.5, dolly: 0.01}}
  - {name: lamp, scene_file: data/scenes/bitterli/lamp/scene.xml, max_depth: 6, camera: {from_scene: true, orbit: -0.5, dolly: 0.01}}
