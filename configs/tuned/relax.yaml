method: relax
params:
  phi_luminance_diffuse: 3.422712
  phi_luminance_specular: 2.585438
  lobe_angle_fraction: 0.6860141
  roughness_fraction: 0.0813065
  depth_threshold: 0.001438989
  clamp_sigma_scale: 2.0
  min_hit_distance_weight: 0.1
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  max_accumulated_frames_diffuse: 30
  max_accumulated_frames_specular: 30
  fast_history_frames: 6
  history_fix_frames: 3
  history_fix_stride: 14.0
  prepass_radius_diffuse: 30.0
  prepass_radius_specular: 50.0
  atrous_iterations: 5
  symmetric_luminance_weight: true
  anti_firefly: false
  virtual_motion: true
  lobe_angle_slack_deg: 0.15
  temperature: 0.0
  fallback_3x3: true
  radius_reference_height: 1080
  variance_of_mean: true
  max_radiance: 65504.0
tuning:
  learned:
  - clamp_sigma_scale
  - depth_threshold
  - lobe_angle_fraction
  - phi_luminance_diffuse
  - phi_luminance_specular
  - roughness_fraction
  bounds:
    phi_luminance_diffuse:
    - 0.05
    - 100.0
    phi_luminance_specular:
    - 0.05
    - 100.0
    lobe_angle_fraction:
    - 0.01
    - 0.99
    roughness_fraction:
    - 0.01
    - 1.0
    depth_threshold:
    - 0.0001
    - 0.1
    clamp_sigma_scale:
    - 0.5
    - 10.0
  validation:
    default:
      diffuse_box_x1:
        psnr: 27.16598880290985
        ssim: 0.8859796412289143
        relmse: 0.02320046885870397
        temporal: 0.017629640673597655
      glossy_gallery_x1:
        psnr: 22.837656140327454
        ssim: 0.8276576735079288
        relmse: 0.18758644675835967
        temporal: 0.041941637297471364
      mirror_glass_x1:
        psnr: 24.227290153503418
        ssim: 0.6403220221400261
        relmse: 0.14269087417051196
        temporal: 0.03549598852793376
      small_lights_x1:
        psnr: 27.945461630821228
        ssim: 0.7862809337675571
        relmse: 0.03436547296587378
        temporal: 0.021023522441585858
      disocclusion_x1:
        psnr: 18.800180792808533
        ssim: 0.533662935718894
        relmse: 0.17275989707559347
        temporal: 0.09080907131234804
      light_switch_x1:
        psnr: 22.43752408027649
        ssim: 0.7426433376967907
        relmse: 0.3637717976234853
        temporal: 0.03058018597463767
    tuned:
      diffuse_box_x1:
        psnr: 27.19094693660736
        ssim: 0.8878744877874851
        relmse: 0.02335936122108251
        temporal: 0.017343525774776936
      glossy_gallery_x1:
        psnr: 22.79020357131958
        ssim: 0.8255954012274742
        relmse: 0.19432947551831603
        temporal: 0.04152638887365659
      mirror_glass_x1:
        psnr: 24.303182005882263
        ssim: 0.6463934257626534
        relmse: 0.13614924577996135
        temporal: 0.03476101470490297
      small_lights_x1:
        psnr: 27.949251890182495
        ssim: 0.789445023983717
        relmse: 0.03452746127732098
        temporal: 0.02069402374327183
      disocclusion_x1:
        psnr: 18.810587167739868
        ssim: 0.5347727984189987
        relmse: 0.1728086182847619
        temporal: 0.09069153070449829
      light_switch_x1:
        psnr: 22.558522820472717
        ssim: 0.7486730180680752
        relmse: 0.3266554648289457
        temporal: 0.02984513305127621
  history:
  - step: 1
    loss: 0.03512987494468689
    skipped: false
  - step: 2
    loss: 0.026562783867120743
    skipped: false
  - step: 3
    loss: 0.07294520735740662
    skipped: false
  - step: 4
    loss: 0.02654930017888546
    skipped: false
  - step: 5
    loss: 0.03732740879058838
    skipped: false
  - step: 6
    loss: 0.02480846270918846
    skipped: false
  - step: 7
    loss: 0.037030842155218124
    skipped: false
  - step: 8
    loss: 0.04875946044921875
    skipped: false
  - step: 9
    loss: 0.027194160968065262
    skipped: false
  - step: 10
    loss: 0.030550241470336914
    skipped: false
  - step: 11
    loss: 0.027970075607299805
    skipped: false
  - step: 12
    loss: 0.03378443419933319
    skipped: false
  - step: 13
    loss: 0.07999264448881149
    skipped: false
  - step: 14
    loss: 0.02472202107310295
    skipped: false
  - step: 15
    loss: 0.03107834979891777
    skipped: false
  - step: 16
    loss: 0.024708973243832588
    skipped: false
  - step: 17
    loss: 0.0392976775765419
    skipped: false
  - step: 18
    loss: 0.02962936833500862
    skipped: false
  - step: 19
    loss: 0.027247153222560883
    skipped: false
  - step: 20
    loss: 0.028185512870550156
    skipped: false
  - step: 21
    loss: 0.03708162158727646
    skipped: false
  - step: 22
    loss: 0.048604924231767654
    skipped: false
  - step: 23
    loss: 0.06303651630878448
    skipped: false
  - step: 24
    loss: 0.02712508663535118
    skipped: false
  - step: 25
    loss: 0.04879767820239067
    skipped: false
  - step: 26
    loss: 0.033800363540649414
    skipped: false
  - step: 27
    loss: 0.03135259449481964
    skipped: false
  - step: 28
    loss: 0.0372869111597538
    skipped: false
  - step: 29
    loss: 0.03728647530078888
    skipped: false
  - step: 30
    loss: 0.04836461693048477
    skipped: false
  - step: 31
    loss: 0.024475114420056343
    skipped: false
  - step: 32
    loss: 0.04683612287044525
    skipped: false
  - step: 33
    loss: 0.0372387059032917
    skipped: false
  - step: 34
    loss: 0.03528488427400589
    skipped: false
  - step: 35
    loss: 0.03112139366567135
    skipped: false
  - step: 36
    loss: 0.027254216372966766
    skipped: false
  - step: 37
    loss: 0.031116357073187828
    skipped: false
  - step: 38
    loss: 0.03527747467160225
    skipped: false
  - step: 39
    loss: 0.027244895696640015
    skipped: false
  - step: 40
    loss: 0.03795495256781578
    skipped: false
  - step: 41
    loss: 0.030588209629058838
    skipped: false
  - step: 42
    loss: 0.03723030164837837
    skipped: false
  - step: 43
    loss: 0.03492891788482666
    skipped: false
  - step: 44
    loss: 0.06305897235870361
    skipped: false
  - step: 45
    loss: 0.034931689500808716
    skipped: false
  - step: 46
    loss: 0.02817707508802414
    skipped: false
  - step: 47
    loss: 0.026735184714198112
    skipped: false
  - step: 48
    loss: 0.033839479088783264
    skipped: false
  - step: 49
    loss: 0.029745958745479584
    skipped: false
  - step: 50
    loss: 0.07998104393482208
    skipped: false
  - step: 51
    loss: 0.03132883086800575
    skipped: false
  - step: 52
    loss: 0.04871315509080887
    skipped: false
  - step: 53
    loss: 0.03710360825061798
    skipped: false
  - step: 54
    loss: 0.028699077665805817
    skipped: false
  - step: 55
    loss: 0.037967417389154434
    skipped: false
  - step: 56
    loss: 0.037106599658727646
    skipped: false
  - step: 57
    loss: 0.06280973553657532
    skipped: false
  - step: 58
    loss: 0.027142174541950226
    skipped: false
  - step: 59
    loss: 0.04859238862991333
    skipped: false
  - step: 60
    loss: 0.03161191940307617
    skipped: false
  - step: 61
    loss: 0.050165776163339615
    skipped: false
  - step: 62
    loss: 0.02469147928059101
    skipped: false
  - step: 63
    loss: 0.037962425500154495
    skipped: false
  - step: 64
    loss: 0.029638472944498062
    skipped: false
  - step: 65
    loss: 0.03795963525772095
    skipped: false
  - step: 66
    loss: 0.04828723147511482
    skipped: false
  - step: 67
    loss: 0.048257388174533844
    skipped: false
  - step: 68
    loss: 0.04840967431664467
    skipped: false
  - step: 69
    loss: 0.03325599431991577
    skipped: false
  - step: 70
    loss: 0.03707563132047653
    skipped: false
  - step: 71
    loss: 0.03729492425918579
    skipped: false
  - step: 72
    loss: 0.049408264458179474
    skipped: false
  - step: 73
    loss: 0.037317950278520584
    skipped: false
  - step: 74
    loss: 0.07932120561599731
    skipped: false
  - step: 75
    loss: 0.037399619817733765
    skipped: false
  - step: 76
    loss: 0.03671000897884369
    skipped: false
  - step: 77
    loss: 0.04795823246240616
    skipped: false
  - step: 78
    loss: 0.027378585189580917
    skipped: false
  - step: 79
    loss: 0.03271942958235741
    skipped: false
  - step: 80
    loss: 0.024445565417408943
    skipped: false
  config:
    method: relax
    learn:
    - phi_luminance_diffuse
    - phi_luminance_specular
    - lobe_angle_fraction
    - roughness_fraction
    - depth_threshold
    - clamp_sigma_scale
    bounds: {}
    init: null
    settings:
      temperature: 1.0
    eval_settings:
      temperature: 0.0
    data:
      train:
      - out/data/neural_train_x1/random_0000
      - out/data/neural_train_x1/random_0001
      - out/data/neural_train_x1/random_0002
      - out/data/neural_train_x1/random_0003
      - out/data/neural_train_x1/random_0004
      - out/data/neural_train_x1/random_0005
      - out/data/neural_train_x1/random_0006
      - out/data/neural_train_x1/random_0007
      - out/data/neural_train_x1/random_0008
      - out/data/neural_train_x1/random_0009
      - out/data/neural_train_x1/random_0010
      - out/data/neural_train_x1/random_0011
      - out/data/neural_train_x1/diffuse_box_1
      - out/data/neural_train_x1/glossy_gallery_1
      - out/data/neural_train_x1/mirror_glass_1
      - out/data/neural_train_x1/small_lights_1
      - out/data/neural_train_x1/disocclusion_1
      - out/data/neural_train_x1/light_switch_1
      val:
      - out/data/val96/diffuse_box_x1
      - out/data/val96/glossy_gallery_x1
      - out/data/val96/mirror_glass_x1
      - out/data/val96/small_lights_x1
      - out/data/val96/disocclusion_x1
      - out/data/val96/light_switch_x1
      renders:
      - config: configs/data/neural_train_x1.yaml
        out: out/data/neural_train_x1
      - config: configs/data/val96.yaml
        out: out/data/val96
      clip_frames: 6
    loss:
      l1_weight: 1.0
      l1_space: tonemap
      temporal_weight: 0.25
      temporal_form: motion_compensated
      temporal_distance: l1
      ssim_window: 11
      perceptual_weight: 0.0
      perceptual_kind: flip
      flip_ppd: 67.02064327658225
      vgg_weights: null
      vgg_layers:
      - relu1_2
      - relu2_2
      - relu3_3
      - relu4_3
      random_features_seed: 0
    optim:
      lr: 0.05
      steps: 80
    run:
      out: runs/tune_relax
      seed: 0
      checkpoint_every: 20
      val_every: 200
      log_every: 5
      tensorboard: true
      threads: 1
      init: null
      stop_after: null
