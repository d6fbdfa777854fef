# The Blender val set (data_gen/blender_valset.py, docs/DATA.md "Blender val set": three bpy-built scenes rendered
# by Cycles, 16 frames at 96x96, 1 spp, 512-spp references, 1x). Made before the bench with
# `python -m rtdenoise.data_gen.blender_valset --out out/data/blender_val --threads 1` (no `renders:` entry: the
# render configs of rtdenoise render are Mitsuba's). Quality rows only (no memory probe, one timing pass).
sequences: [out/data/blender_val/interior_x1, out/data/blender_val/metal_table_x1, out/data/blender_val/lamps_x1]
repeats: 1
flip_every: 4
memory: false
live_levels: [4]
methods:
  - {name: noisy, method: noisy}
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: relax, method: relax}
  - {name: affinity, method: neural}   # the default network (models/checkpoints/affinity.pt), trained on Mitsuba frames only
  - {name: unet-tiny, method: neural, model: unet_x1.pt, scales: [1.0]}   # the U-Net/KPN
  - {name: oidn-fast, method: oidn-fast}
  - {name: oidn-balanced, method: oidn-balanced}
