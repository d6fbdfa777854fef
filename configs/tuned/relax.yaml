method: relax
params:
  phi_luminance_diffuse: 2.413274
  phi_luminance_specular: 2.943937
  lobe_angle_fraction: 0.73847
  roughness_fraction: 0.2522784
  depth_threshold: 0.005125657
  clamp_sigma_scale: 0.9271801
  antilag_acceleration: 0.5943223
  antilag_reset: 0.7350175
  antilag_spatial_sigma_scale: 4.5
  antilag_temporal_sigma_scale: 0.5
  factor_alpha: 0.1
  factor_box_sigma: 1.05901
  min_hit_distance_weight: 0.1
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  firefly_ratio: 2.5
  firefly_sigma: 5.0
  max_accumulated_frames_diffuse: 30
  max_accumulated_frames_specular: 30
  fast_history_frames: 6
  moments_at_slow_rate: true
  history_fix_frames: 3
  history_fix_stride: 14.0
  prepass_radius_diffuse: 0.0
  prepass_radius_specular: 0.0
  atrous_iterations: 5
  lobe_fraction_per_step: true
  symmetric_luminance_weight: true
  young_spatial_frames: 1
  anti_firefly: false
  virtual_motion: true
  virtual_hitdist_min_3x3: true
  virtual_curvature: true
  lobe_angle_slack_deg: 0.15
  nrd_factors: true
  supersample_factors: true
  factors_at_output: true
  emission_minmax_box: true
  emission_surface_motion: 2.0
  emission_sample_hold: true
  emission_hold_clamp: true
  emission_restart: true
  factor_energy_radius: 32
  factor_presence: true
  temperature: 0.0
  fallback_3x3: true
  history_at_sample: false
  radius_reference_height: 1080
  history_confidence: true
  gradient_tolerance: 0.0
  gradient_iterations: 3
  lambda_max_3x3: true
  gradient_sigma_n: 128.0
  variance_of_mean: true
  max_radiance: 65504.0
tuning:
  learned:
  - antilag_acceleration
  - antilag_reset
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
    antilag_acceleration:
    - 0.0
    - 1.0
    antilag_reset:
    - 0.0
    - 1.0
    factor_box_sigma:
    - 0.0
    - 15.0
  validation:
    default:
      diffuse_box_x1:
        psnr: 30.54181671142578
        ssim: 0.8959338814020157
        relmse: 0.04446369031211361
        temporal: 0.015139382953445116
        energy: 0.9923198234379524
        halo_db: 8.500679319009146
        edge_hue: 4.753699881105405
      glossy_gallery_x1:
        psnr: 25.09901261329651
        ssim: 0.8677028976380825
        relmse: 0.27671945933252573
        temporal: 0.024653714274366696
        energy: 0.9779929662194468
        halo_db: 6.899311798574734
        edge_hue: 4.524603800001188
      mirror_glass_x1:
        psnr: 25.413078784942627
        ssim: 0.677808128297329
        relmse: 0.07856854074634612
        temporal: 0.03162918947637081
        energy: 0.9255241182257987
        halo_db: 3.671359394813409
        edge_hue: 5.3765225116967885
      small_lights_x1:
        psnr: 28.254220962524414
        ssim: 0.797545537352562
        relmse: 88.81434581091162
        temporal: 0.02000679448246956
        energy: 0.9266578229625537
        halo_db: 11.529756865950427
        edge_hue: 5.710711898962236
      disocclusion_x1:
        psnr: 24.651018857955933
        ssim: 0.6961063779890537
        relmse: 0.6911943256855011
        temporal: 0.03589819284776847
        energy: 0.9761660045689844
        halo_db: 8.631815972701883
        edge_hue: 2.199874501131392
      light_switch_x1:
        psnr: 28.141543745994568
        ssim: 0.8117917440831661
        relmse: 0.22095150174573064
        temporal: 0.021556757328410944
        energy: 0.995125766145595
        halo_db: 11.702286642401841
        edge_hue: 3.856478959403637
    tuned:
      diffuse_box_x1:
        psnr: 30.737216353416443
        ssim: 0.9022654928267002
        relmse: 0.043476873834151775
        temporal: 0.01471506127466758
        energy: 0.991434683475699
        halo_db: 8.790161442648262
        edge_hue: 4.833108073892206
      glossy_gallery_x1:
        psnr: 25.27035140991211
        ssim: 0.8691687509417534
        relmse: 0.27024414809420705
        temporal: 0.024174864590168
        energy: 0.9756153279462607
        halo_db: 7.093772873391604
        edge_hue: 4.58759596042689
      mirror_glass_x1:
        psnr: 25.3135324716568
        ssim: 0.6791592575609684
        relmse: 0.0797823288012296
        temporal: 0.031156087418397267
        energy: 0.9235076255126166
        halo_db: 3.634712088509018
        edge_hue: 5.460232745886972
      small_lights_x1:
        psnr: 28.21640110015869
        ssim: 0.801486898213625
        relmse: 88.81287792546209
        temporal: 0.01975516453385353
        energy: 0.9250228285171794
        halo_db: 11.497878137708629
        edge_hue: 5.746327838506309
      disocclusion_x1:
        psnr: 24.732118129730225
        ssim: 0.6979119293391705
        relmse: 0.6891799233853817
        temporal: 0.0356766531864802
        energy: 0.976804778938574
        halo_db: 8.727234770243072
        edge_hue: 2.2595650053016123
      light_switch_x1:
        psnr: 28.4278005361557
        ssim: 0.8269567489624023
        relmse: 0.22043560515157878
        temporal: 0.020452844289441902
        energy: 0.9949501688078933
        halo_db: 12.11603533316515
        edge_hue: 4.234719251047879
  history:
  - step: 1
    loss: 0.031669653952121735
    skipped: false
  - step: 2
    loss: 0.024927061051130295
    skipped: false
  - step: 3
    loss: 0.030084483325481415
    skipped: false
  - step: 4
    loss: 0.024830620735883713
    skipped: false
  - step: 5
    loss: 0.030826037749648094
    skipped: false
  - step: 6
    loss: 0.0217340849339962
    skipped: false
  - step: 7
    loss: 0.03054085746407509
    skipped: false
  - step: 8
    loss: 0.04528487101197243
    skipped: false
  - step: 9
    loss: 0.022578176110982895
    skipped: false
  - step: 10
    loss: 0.026960033923387527
    skipped: false
  - step: 11
    loss: 0.022648807615041733
    skipped: false
  - step: 12
    loss: 0.02967236004769802
    skipped: false
  - step: 13
    loss: 0.050604209303855896
    skipped: false
  - step: 14
    loss: 0.02173674665391445
    skipped: false
  - step: 15
    loss: 0.027668505907058716
    skipped: false
  - step: 16
    loss: 0.021733762696385384
    skipped: false
  - step: 17
    loss: 0.03102613054215908
    skipped: false
  - step: 18
    loss: 0.029225153848528862
    skipped: false
  - step: 19
    loss: 0.022575978189706802
    skipped: false
  - step: 20
    loss: 0.02312636375427246
    skipped: false
  - step: 21
    loss: 0.03171428665518761
    skipped: false
  - step: 22
    loss: 0.04495491087436676
    skipped: false
  - step: 23
    loss: 0.026701295748353004
    skipped: false
  - step: 24
    loss: 0.02516620047390461
    skipped: false
  - step: 25
    loss: 0.0388311892747879
    skipped: false
  - step: 26
    loss: 0.02927011251449585
    skipped: false
  - step: 27
    loss: 0.02692759782075882
    skipped: false
  - step: 28
    loss: 0.03062063828110695
    skipped: false
  - step: 29
    loss: 0.03061109222471714
    skipped: false
  - step: 30
    loss: 0.04512632265686989
    skipped: false
  - step: 31
    loss: 0.02150293067097664
    skipped: false
  - step: 32
    loss: 0.04193011671304703
    skipped: false
  - step: 33
    loss: 0.03038262203335762
    skipped: false
  - step: 34
    loss: 0.03120395727455616
    skipped: false
  - step: 35
    loss: 0.0275333933532238
    skipped: false
  - step: 36
    loss: 0.025028899312019348
    skipped: false
  - step: 37
    loss: 0.027520235627889633
    skipped: false
  - step: 38
    loss: 0.031192010268568993
    skipped: false
  - step: 39
    loss: 0.02503170259296894
    skipped: false
  - step: 40
    loss: 0.0298154316842556
    skipped: false
  - step: 41
    loss: 0.02643927000463009
    skipped: false
  - step: 42
    loss: 0.030346550047397614
    skipped: false
  - step: 43
    loss: 0.030379589647054672
    skipped: false
  - step: 44
    loss: 0.026410771533846855
    skipped: false
  - step: 45
    loss: 0.030355539172887802
    skipped: false
  - step: 46
    loss: 0.023128636181354523
    skipped: false
  - step: 47
    loss: 0.023611735552549362
    skipped: false
  - step: 48
    loss: 0.02907593920826912
    skipped: false
  - step: 49
    loss: 0.029496870934963226
    skipped: false
  - step: 50
    loss: 0.050382427871227264
    skipped: false
  - step: 51
    loss: 0.026874203234910965
    skipped: false
  - step: 52
    loss: 0.0390387624502182
    skipped: false
  - step: 53
    loss: 0.028750643134117126
    skipped: false
  - step: 54
    loss: 0.023633291944861412
    skipped: false
  - step: 55
    loss: 0.029791750013828278
    skipped: false
  - step: 56
    loss: 0.0287457425147295
    skipped: false
  - step: 57
    loss: 0.02628565952181816
    skipped: false
  - step: 58
    loss: 0.02515403926372528
    skipped: false
  - step: 59
    loss: 0.04489235207438469
    skipped: false
  - step: 60
    loss: 0.027688730508089066
    skipped: false
  - step: 61
    loss: 0.03991091623902321
    skipped: false
  - step: 62
    loss: 0.021732619032263756
    skipped: false
  - step: 63
    loss: 0.02977626584470272
    skipped: false
  - step: 64
    loss: 0.029170429334044456
    skipped: false
  - step: 65
    loss: 0.029774261638522148
    skipped: false
  - step: 66
    loss: 0.04510538652539253
    skipped: false
  - step: 67
    loss: 0.04510408267378807
    skipped: false
  - step: 68
    loss: 0.04487477242946625
    skipped: false
  - step: 69
    loss: 0.03202271834015846
    skipped: false
  - step: 70
    loss: 0.02876337617635727
    skipped: false
  - step: 71
    loss: 0.030546901747584343
    skipped: false
  - step: 72
    loss: 0.04328281432390213
    skipped: false
  - step: 73
    loss: 0.030319027602672577
    skipped: false
  - step: 74
    loss: 0.04888114705681801
    skipped: false
  - step: 75
    loss: 0.031652748584747314
    skipped: false
  - step: 76
    loss: 0.02865522727370262
    skipped: false
  - step: 77
    loss: 0.04509665071964264
    skipped: false
  - step: 78
    loss: 0.025016164407134056
    skipped: false
  - step: 79
    loss: 0.02843005396425724
    skipped: false
  - step: 80
    loss: 0.02150830067694187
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
    - antilag_acceleration
    - antilag_reset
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
      energy_weight: 0.0
      energy_block: 8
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
