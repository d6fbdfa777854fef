# A quick look at the real-scene split (configs/data/real_scenes.yaml): five of its scenes at scale 1 only, 8 frames
# at 96x96, 256-spp references; about 10 minutes on 2 free cores. A smaller check than the split itself (the
# acceptance numbers are on real_scenes.yaml); testing only, never training or tuning.
defaults:
  family: xml
  frames: 8
  output_size: [96, 96]
  spp: 1
  reference_spp: 256
  reshade: true
sequences:
- name: cornell-box_x1
  scale: 1
  scene_file: data/scenes/bitterli/cornell-box/scene.xml
  max_depth: 5
  camera: {from_scene: true, orbit: 0.5, dolly: 0.01}
- name: bathroom2_x1
  scale: 1
  scene_file: data/scenes/bitterli/bathroom2/scene.xml
  max_depth: 6
  camera: {from_scene: true, orbit: -0.5, dolly: 0.01}
- name: staircase_x1
  scale: 1
  scene_file: data/scenes/bitterli/staircase/scene.xml
  max_depth: 6
  camera: {from_scene: true, orbit: 0.5, dolly: 0.01}
- name: glass-of-water_x1
  scale: 1
  scene_file: data/scenes/bitterli/glass-of-water/scene.xml
  max_depth: 8
  camera: {from_scene: true, orbit: 0.5, dolly: 0.01}
- name: lamp_x1
  scale: 1
  scene_file: data/scenes/bitterli/lamp/scene.xml
  max_depth: 6
  camera: {from_scene: true, orbit: -0.5, dolly: 0.01}
