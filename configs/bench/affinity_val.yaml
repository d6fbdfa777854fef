# The affinity filter network beside the methods it is meant to beat, on the validation renders
# (configs/data/val96.yaml, both scales). A few minutes on 2 cores. Give the model with
#   rtdenoise bench configs/bench/affinity_val.yaml --out DIR   (affinity-prior: an untrained model saved at runs/affinity_prior/model.pt)
sequences: [out/data/val96/diffuse_box_x1, out/data/val96/diffuse_box_x2, out/data/val96/glossy_gallery_x1,
            out/data/val96/glossy_gallery_x2, out/data/val96/mirror_glass_x1, out/data/val96/mirror_glass_x2,
            out/data/val96/small_lights_x1, out/data/val96/small_lights_x2, out/data/val96/disocclusion_x1,
            out/data/val96/disocclusion_x2, out/data/val96/light_switch_x1, out/data/val96/light_switch_x2]
renders: [{config: configs/data/val96.yaml, out: out/data/val96}]
repeats: 1
flip: false
memory: false
frame_pngs: false
methods:
  - {name: svgf, method: svgf}
  - {name: asvgf, method: asvgf}
  - {name: asvgf-tuned, method: asvgf, params: configs/tuned/asvgf.yaml}
  - {name: relax, method: relax}
  - {name: oidn-balanced, method: oidn-balanced}
  - {name: affinity, method: neural}   # the default network (models/checkpoints/affinity.pt), every scale
  - {name: unet-tiny, method: neural, model: unet_x1.pt, scales: [1.0]}   # the U-Net/KPN
  - {name: unet-tiny, method: neural, model: unet_x2.pt, scales: [2.0]}
  - {name: affinity-prior, method: neural, model: runs/affinity_prior/model.pt}   # untrained: the SVGF-like prior
