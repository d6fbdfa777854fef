method: relax
params:
  phi_luminance_diffuse: 2.115032
  phi_luminance_specular: 2.33559
  lobe_angle_fraction: 0.5902739
  roughness_fraction: 0.2515527
  depth_threshold: 0.005682556
  clamp_sigma_scale: 2.0
  factor_alpha: 0.1
  factor_box_sigma: 1.042532
  min_hit_distance_weight: 0.1
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  max_accumulated_frames_diffuse: 30
  max_accumulated_frames_specular: 30
  fast_history_frames: 6
  history_fix_frames: 3
  history_fix_stride: 14.0
  prepass_radius_diffuse: 0.0
  prepass_radius_specular: 0.0
  atrous_iterations: 5
  symmetric_luminance_weight: true
  young_spatial_frames: 1
  anti_firefly: false
  virtual_motion: true
  lobe_angle_slack_deg: 0.15
  supersample_factors: true
  factors_at_output: true
  temperature: 0.0
  fallback_3x3: true
  radius_reference_height: 1080
  variance_of_mean: true
  max_radiance: 65504.0
tuning:
  learned:
  - clamp_sigma_scale
  - depth_threshold
  - factor_box_sigma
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
    factor_box_sigma:
    - 0.0
    - 15.0
  validation:
    default:
      diffuse_box_x1:
        psnr: 30.548150181770325
        ssim: 0.9001476429402828
        relmse: 0.0439814401906915
        temporal: 0.01525388037165006
      glossy_gallery_x1:
        psnr: 24.69030511379242
        ssim: 0.858337577432394
        relmse: 0.3239141134545207
        temporal: 0.026373004044095674
      mirror_glass_x1:
        psnr: 25.929958701133728
        ssim: 0.6619334854185581
        relmse: 0.1118706064298749
        temporal: 0.03236931065718333
      small_lights_x1:
        psnr: 28.27046048641205
        ssim: 0.7918576300144196
        relmse: 53.0725267957896
        temporal: 0.020977443705002468
      disocclusion_x1:
        psnr: 24.634103655815125
        ssim: 0.6949387192726135
        relmse: 0.7142135933972895
        temporal: 0.036072054877877235
      light_switch_x1:
        psnr: 23.45379114151001
        ssim: 0.753046415746212
        relmse: 0.4600762228947133
        temporal: 0.028473283847173056
    tuned:
      diffuse_box_x1:
        psnr: 30.5449081659317
        ssim: 0.9006792604923248
        relmse: 0.044093030504882336
        temporal: 0.015185550351937612
      glossy_gallery_x1:
        psnr: 24.670665740966797
        ssim: 0.8578980341553688
        relmse: 0.32682121731340885
        temporal: 0.026276994744936624
      mirror_glass_x1:
        psnr: 25.965222120285034
        ssim: 0.6646792441606522
        relmse: 0.11020051641389728
        temporal: 0.032117120921611786
      small_lights_x1:
        psnr: 28.27729058265686
        ssim: 0.793894674628973
        relmse: 54.76444145361893
        temporal: 0.02077165717879931
      disocclusion_x1:
        psnr: 24.635613799095154
        ssim: 0.6952260658144951
        relmse: 0.7112939548678696
        temporal: 0.03602893464267254
      light_switch_x1:
        psnr: 23.4337215423584
        ssim: 0.7546569816768169
        relmse: 0.45917346118949354
        temporal: 0.028333591048916182
  history:
  - step: 1
    loss: 0.03222404047846794
    skipped: false
  - step: 2
    loss: 0.02547295391559601
    skipped: false
  - step: 3
    loss: 0.07031399011611938
    skipped: false
  - step: 4
    loss: 0.02544092759490013
    skipped: false
  - step: 5
    loss: 0.03078523650765419
    skipped: false
  - step: 6
    loss: 0.0221090167760849
    skipped: false
  - step: 7
    loss: 0.030287066474556923
    skipped: false
  - step: 8
    loss: 0.04443107545375824
    skipped: false
  - step: 9
    loss: 0.023123040795326233
    skipped: false
  - step: 10
    loss: 0.027202749624848366
    skipped: false
  - step: 11
    loss: 0.023892732337117195
    skipped: false
  - step: 12
    loss: 0.03090900182723999
    skipped: false
  - step: 13
    loss: 0.05065217241644859
    skipped: false
  - step: 14
    loss: 0.022097887471318245
    skipped: false
  - step: 15
    loss: 0.027804231271147728
    skipped: false
  - step: 16
    loss: 0.022095870226621628
    skipped: false
  - step: 17
    loss: 0.03218325972557068
    skipped: false
  - step: 18
    loss: 0.029434164986014366
    skipped: false
  - step: 19
    loss: 0.023097332566976547
    skipped: false
  - step: 20
    loss: 0.025047559291124344
    skipped: false
  - step: 21
    loss: 0.03248123824596405
    skipped: false
  - step: 22
    loss: 0.044869523495435715
    skipped: false
  - step: 23
    loss: 0.06003802642226219
    skipped: false
  - step: 24
    loss: 0.026165904477238655
    skipped: false
  - step: 25
    loss: 0.0394819937646389
    skipped: false
  - step: 26
    loss: 0.030767938122153282
    skipped: false
  - step: 27
    loss: 0.027582835406064987
    skipped: false
  - step: 28
    loss: 0.030754754319787025
    skipped: false
  - step: 29
    loss: 0.03075883351266384
    skipped: false
  - step: 30
    loss: 0.04411788284778595
    skipped: false
  - step: 31
    loss: 0.021924519911408424
    skipped: false
  - step: 32
    loss: 0.04235074296593666
    skipped: false
  - step: 33
    loss: 0.030606327578425407
    skipped: false
  - step: 34
    loss: 0.032056815922260284
    skipped: false
  - step: 35
    loss: 0.02777058258652687
    skipped: false
  - step: 36
    loss: 0.026100661605596542
    skipped: false
  - step: 37
    loss: 0.027760693803429604
    skipped: false
  - step: 38
    loss: 0.032082974910736084
    skipped: false
  - step: 39
    loss: 0.02609080635011196
    skipped: false
  - step: 40
    loss: 0.030048010870814323
    skipped: false
  - step: 41
    loss: 0.02702772617340088
    skipped: false
  - step: 42
    loss: 0.03057611733675003
    skipped: false
  - step: 43
    loss: 0.03129962831735611
    skipped: false
  - step: 44
    loss: 0.06016935035586357
    skipped: false
  - step: 45
    loss: 0.031292859464883804
    skipped: false
  - step: 46
    loss: 0.025027966126799583
    skipped: false
  - step: 47
    loss: 0.024422189220786095
    skipped: false
  - step: 48
    loss: 0.030781522393226624
    skipped: false
  - step: 49
    loss: 0.029651258140802383
    skipped: false
  - step: 50
    loss: 0.050573017448186874
    skipped: false
  - step: 51
    loss: 0.027618668973445892
    skipped: false
  - step: 52
    loss: 0.03960060700774193
    skipped: false
  - step: 53
    loss: 0.029155824333429337
    skipped: false
  - step: 54
    loss: 0.02453509345650673
    skipped: false
  - step: 55
    loss: 0.03003638982772827
    skipped: false
  - step: 56
    loss: 0.029158443212509155
    skipped: false
  - step: 57
    loss: 0.06009651720523834
    skipped: false
  - step: 58
    loss: 0.026139451190829277
    skipped: false
  - step: 59
    loss: 0.04483291879296303
    skipped: false
  - step: 60
    loss: 0.02831987664103508
    skipped: false
  - step: 61
    loss: 0.040827859193086624
    skipped: false
  - step: 62
    loss: 0.02208643965423107
    skipped: false
  - step: 63
    loss: 0.030042611062526703
    skipped: false
  - step: 64
    loss: 0.029412487521767616
    skipped: false
  - step: 65
    loss: 0.030040709301829338
    skipped: false
  - step: 66
    loss: 0.04416174441576004
    skipped: false
  - step: 67
    loss: 0.044158391654491425
    skipped: false
  - step: 68
    loss: 0.04482381418347359
    skipped: false
  - step: 69
    loss: 0.031714342534542084
    skipped: false
  - step: 70
    loss: 0.02917126566171646
    skipped: false
  - step: 71
    loss: 0.03066064789891243
    skipped: false
  - step: 72
    loss: 0.04486295208334923
    skipped: false
  - step: 73
    loss: 0.030568961054086685
    skipped: false
  - step: 74
    loss: 0.04938105493783951
    skipped: false
  - step: 75
    loss: 0.03248314559459686
    skipped: false
  - step: 76
    loss: 0.029060492292046547
    skipped: false
  - step: 77
    loss: 0.0441180095076561
    skipped: false
  - step: 78
    loss: 0.026086334139108658
    skipped: false
  - step: 79
    loss: 0.029409054666757584
    skipped: false
  - step: 80
    loss: 0.021891340613365173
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
    - factor_box_sigma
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
