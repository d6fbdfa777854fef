# The full bench: every method on the validation renders (configs/data/val96.yaml: 6 families x scales 1 and 2,
# 16 frames at 96x96 output). Target: under 30 minutes on 2 cores. Numbers in docs/BENCHMARKS.md.
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x1,
            out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x1, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x1, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x1,
            out/data/val96/disocclusion_x2, out/data/val96/light_switch_x1, out/data/val96/light_switch_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
repeats: 1
flip_every: 4
methods:
  - {name: noisy, method: noisy}
  - {name: bilateral, method: bilateral}
  - {name: svgf, method: svgf}
  - {name: svgf-frame-factors, method: svgf, overrides: {supersample_factors: false}}   # the paper's remodulation
  - {name: svgf-input-factors, method: svgf, overrides: {factors_at_output: false}, scales: [2.0]}   # upscaling: factors accumulated at input size, then bicubic
  - {name: svgf-full, method: svgf, full_pipeline: true}
  - {name: svgf-tuned, method: svgf, params: configs/tuned/svgf.yaml}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-frame-factors, method: asvgf, overrides: {supersample_factors: false}}
  - {name: asvgf-input-factors, method: asvgf, overrides: {factors_at_output: false}, scales: [2.0]}
  - {name: asvgf-fixed5, method: asvgf, overrides: {adaptive_levels: false}}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: relax, method: relax}
  - {name: relax-frame-factors, method: relax, overrides: {supersample_factors: false}}
  - {name: relax-input-factors, method: relax, overrides: {factors_at_output: false}, scales: [2.0]}
  - {name: relax-full, method: relax, full_pipeline: true}   # every path: what 'only what the scene needs' saves
  - {name: relax-tuned, method: relax, params: configs/tuned/relax.yaml}
  # each followed by the engine's temporal anti-aliasing pass (rtdenoise.denoise.taa, Falcor's defaults)
  - {name: bilateral+taa, method: bilateral, taa: true}
  - {name: svgf+taa, method: svgf, taa: true}
  - {name: asvgf+taa, method: asvgf, taa: true}
  - {name: relax+taa, method: relax, taa: true}
  - {name: affinity, method: neural}   # the default network (models/checkpoints/affinity.pt), every scale
  - {name: unet-tiny, method: neural, model: unet_x1.pt, scales: [1.0]}   # the U-Net/KPN
  - {name: unet-tiny, method: neural, model: unet_x2.pt, scales: [2.0]}
  - {name: affinity+taa, method: neural, taa: true}
  - {name: unet-tiny-onnx, method: onnx, model: models/checkpoints/unet_x1.onnx, scales: [1.0]}
  - {name: unet-tiny-onnx, method: onnx, model: models/checkpoints/unet_x2.onnx, scales: [2.0]}
  - {name: neural-small, method: neural, model: models/checkpoints/small_x1.pt, scales: [1.0]}   # 1x only (docs/MODELS.md)
  - {name: neural-small-onnx, method: onnx, model: models/checkpoints/small_x1.onnx, scales: [1.0]}
  - {name: neural-base, method: neural, model: models/checkpoints/base_x1.pt, scales: [1.0]}
  - {name: neural-base-onnx, method: onnx, model: models/checkpoints/base_x1.onnx, scales: [1.0]}
  - {name: oidn-fast, method: oidn-fast}
  - {name: oidn-balanced, method: oidn-balanced}
  - {name: oidn-high, method: oidn-high}
  - {name: oidn-balanced+taa, method: oidn-balanced, taa: true}
