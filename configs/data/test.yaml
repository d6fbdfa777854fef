# Test data: NEVER used for training, tuning or model selection (report numbers on it once a method is frozen).
# Six held-out families (data_gen/scenes_heldout.py) that no training or val config renders: thin geometry
# (fence), a rolling textured ball over a tiled floor (rolling_ball), sky + sun outdoors (sky_exterior), many
# small lights (light_corridor), glass (glass_shelf), a fast turn and a hard cut (camera_cut, cut at frame 8).
# Each at scale 1 and 2; the two scales share one reference render. 16 frames, 128x128 output, 512-spp
# references, reshade for A-SVGF. Seeds 9000+ are used by no other config. Cost: docs/DATA.md (data card).
defaults:
  frames: 16
  output_size: [128, 128]
  spp: 1
  reference_spp: 512
  reshade: true
  max_depth: 5
sequences:
  - {name: fence_x1, family: fence, seed: 9000, scale: 1}
  - {name: fence_x2, family: fence, seed: 9000, scale: 2}
  - {name: rolling_ball_x1, family: rolling_ball, seed: 9001, scale: 1}
  - {name: rolling_ball_x2, family: rolling_ball, seed: 9001, scale: 2}
  - {name: sky_exterior_x1, family: sky_exterior, seed: 9002, scale: 1}
  - {name: sky_exterior_x2, family: sky_exterior, seed: 9002, scale: 2}
  - {name: light_corridor_x1, family: light_corridor, seed: 9003, scale: 1}
  - {name: light_corridor_x2, family: light_corridor, seed: 9003, scale: 2}
  - {name: glass_shelf_x1, family: glass_shelf, seed: 9004, scale: 1}
  - {name: glass_shelf_x2, family: glass_shelf, seed: 9004, scale: 2}
  - {name: camera_cut_x1, family: camera_cut, seed: 9005, scale: 1}
  - {name: camera_cut_x2, family: camera_cut, seed: 9005, scale: 2}
