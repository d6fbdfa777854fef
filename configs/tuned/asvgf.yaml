method: asvgf
params:
  alpha_color: 0.05
  alpha_moments: 0.3783915
  sigma_l: 3.516589
  sigma_z: 4.814604
  sigma_n: 17.96138
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  factor_alpha: 0.1
  factor_box_sigma: 1.050553
  symmetric_luminance_weight: true
  levels: 5
  feedback_level: -1
  variance_of_mean: true
  supersample_factors: true
  factors_at_output: true
  max_history: 32
  variance_history: 4
  spatial_filters_color: false
  spatial_variance_radius: 3
  temperature: 0.0
  use_object_id: false
  fallback_3x3: true
  specular_in_albedo: true
  albedo_eps: 0.001
  max_radiance: 65504.0
  gradient_tolerance: 0.0009999999
  history_shrink_power: 10.0
  gradient_iterations: 3
  lambda_max_3x3: true
  adaptive_levels: true
  min_levels: 1
  target_noise: 0.1
  sparse_below: 0.12
tuning:
  learned:
  - alpha_color
  - alpha_moments
  - factor_box_sigma
  - gradient_tolerance
  - history_shrink_power
  - sigma_l
  - sigma_n
  - sigma_z
  bounds:
    alpha_color:
    - 0.005
    - 1.0
    alpha_moments:
    - 0.005
    - 1.0
    sigma_l:
    - 0.1
    - 200.0
    sigma_z:
    - 0.01
    - 100.0
    sigma_n:
    - 1.0
    - 512.0
    gradient_tolerance:
    - 0.0
    - 10.0
    history_shrink_power:
    - 0.0
    - 50.0
    factor_box_sigma:
    - 0.0
    - 15.0
  validation:
    default:
      diffuse_box_x1:
        psnr: 30.49621868133545
        ssim: 0.8780391067266464
        relmse: 0.04396485607139766
        temporal: 0.01791893591483434
      glossy_gallery_x1:
        psnr: 24.74188756942749
        ssim: 0.8466082401573658
        relmse: 0.28871199022978544
        temporal: 0.030014865969618162
      mirror_glass_x1:
        psnr: 25.520517230033875
        ssim: 0.6240029372274876
        relmse: 0.14134366298094392
        temporal: 0.03531540719171365
      small_lights_x1:
        psnr: 27.31669318675995
        ssim: 0.759305577725172
        relmse: 53.09506039903499
        temporal: 0.02415458597242832
      disocclusion_x1:
        psnr: 24.984577417373657
        ssim: 0.6881963424384594
        relmse: 0.7095708618871868
        temporal: 0.036569762602448465
      light_switch_x1:
        psnr: 28.54286754131317
        ssim: 0.814307164400816
        relmse: 0.12617601081728935
        temporal: 0.022100588182608287
    tuned:
      diffuse_box_x1:
        psnr: 30.534013748168945
        ssim: 0.8874456845223904
        relmse: 0.04381052509415895
        temporal: 0.017081217467784883
      glossy_gallery_x1:
        psnr: 24.472970128059387
        ssim: 0.8489459045231342
        relmse: 0.3074891329742968
        temporal: 0.026159632951021194
      mirror_glass_x1:
        psnr: 25.871163725852966
        ssim: 0.6401058174669743
        relmse: 0.10724060609936714
        temporal: 0.03382556401193142
      small_lights_x1:
        psnr: 27.993053317070007
        ssim: 0.7778876349329948
        relmse: 55.09417577646673
        temporal: 0.021626380955179533
      disocclusion_x1:
        psnr: 24.985693335533142
        ssim: 0.6913655810058117
        relmse: 0.7061180858872831
        temporal: 0.03613004696865876
      light_switch_x1:
        psnr: 28.358614563941956
        ssim: 0.8204852938652039
        relmse: 0.12551052728667855
        temporal: 0.02107905298471451
  history:
  - step: 1
    loss: 0.03215140476822853
    skipped: false
  - step: 2
    loss: 0.025922328233718872
    skipped: false
  - step: 3
    loss: 0.07105660438537598
    skipped: false
  - step: 4
    loss: 0.025812262669205666
    skipped: false
  - step: 5
    loss: 0.03196854889392853
    skipped: false
  - step: 6
    loss: 0.022482646629214287
    skipped: false
  - step: 7
    loss: 0.03124920092523098
    skipped: false
  - step: 8
    loss: 0.04562049359083176
    skipped: false
  - step: 9
    loss: 0.02337307296693325
    skipped: false
  - step: 10
    loss: 0.026689374819397926
    skipped: false
  - step: 11
    loss: 0.023907030001282692
    skipped: false
  - step: 12
    loss: 0.031611669808626175
    skipped: false
  - step: 13
    loss: 0.049816329032182693
    skipped: false
  - step: 14
    loss: 0.022373974323272705
    skipped: false
  - step: 15
    loss: 0.028573371469974518
    skipped: false
  - step: 16
    loss: 0.022357957437634468
    skipped: false
  - step: 17
    loss: 0.03236109018325806
    skipped: false
  - step: 18
    loss: 0.029390303418040276
    skipped: false
  - step: 19
    loss: 0.02330823615193367
    skipped: false
  - step: 20
    loss: 0.025288444012403488
    skipped: false
  - step: 21
    loss: 0.03260147199034691
    skipped: false
  - step: 22
    loss: 0.04532650113105774
    skipped: false
  - step: 23
    loss: 0.06103619188070297
    skipped: false
  - step: 24
    loss: 0.02584056369960308
    skipped: false
  - step: 25
    loss: 0.03949630632996559
    skipped: false
  - step: 26
    loss: 0.030994175001978874
    skipped: false
  - step: 27
    loss: 0.02671229839324951
    skipped: false
  - step: 28
    loss: 0.031199613586068153
    skipped: false
  - step: 29
    loss: 0.031186915934085846
    skipped: false
  - step: 30
    loss: 0.04488356038928032
    skipped: false
  - step: 31
    loss: 0.021989380940794945
    skipped: false
  - step: 32
    loss: 0.042537420988082886
    skipped: false
  - step: 33
    loss: 0.031083039939403534
    skipped: false
  - step: 34
    loss: 0.03145856410264969
    skipped: false
  - step: 35
    loss: 0.028088266029953957
    skipped: false
  - step: 36
    loss: 0.025555098429322243
    skipped: false
  - step: 37
    loss: 0.028058497235178947
    skipped: false
  - step: 38
    loss: 0.03141303360462189
    skipped: false
  - step: 39
    loss: 0.025458810850977898
    skipped: false
  - step: 40
    loss: 0.03031383454799652
    skipped: false
  - step: 41
    loss: 0.026087932288646698
    skipped: false
  - step: 42
    loss: 0.030941525474190712
    skipped: false
  - step: 43
    loss: 0.03149189054965973
    skipped: false
  - step: 44
    loss: 0.06122966483235359
    skipped: false
  - step: 45
    loss: 0.03145185485482216
    skipped: false
  - step: 46
    loss: 0.02514711208641529
    skipped: false
  - step: 47
    loss: 0.024439066648483276
    skipped: false
  - step: 48
    loss: 0.030624262988567352
    skipped: false
  - step: 49
    loss: 0.029699048027396202
    skipped: false
  - step: 50
    loss: 0.04976501688361168
    skipped: false
  - step: 51
    loss: 0.02650546096265316
    skipped: false
  - step: 52
    loss: 0.039675548672676086
    skipped: false
  - step: 53
    loss: 0.029349926859140396
    skipped: false
  - step: 54
    loss: 0.024716677144169807
    skipped: false
  - step: 55
    loss: 0.030188672244548798
    skipped: false
  - step: 56
    loss: 0.029379818588495255
    skipped: false
  - step: 57
    loss: 0.06110765412449837
    skipped: false
  - step: 58
    loss: 0.02562483586370945
    skipped: false
  - step: 59
    loss: 0.04500408098101616
    skipped: false
  - step: 60
    loss: 0.028338409960269928
    skipped: false
  - step: 61
    loss: 0.040683526545763016
    skipped: false
  - step: 62
    loss: 0.022384464740753174
    skipped: false
  - step: 63
    loss: 0.030160212889313698
    skipped: false
  - step: 64
    loss: 0.02920689433813095
    skipped: false
  - step: 65
    loss: 0.03014739416539669
    skipped: false
  - step: 66
    loss: 0.04471812769770622
    skipped: false
  - step: 67
    loss: 0.04471476003527641
    skipped: false
  - step: 68
    loss: 0.04500330239534378
    skipped: false
  - step: 69
    loss: 0.031121470034122467
    skipped: false
  - step: 70
    loss: 0.029287904500961304
    skipped: false
  - step: 71
    loss: 0.030835432931780815
    skipped: false
  - step: 72
    loss: 0.04468054324388504
    skipped: false
  - step: 73
    loss: 0.030790656805038452
    skipped: false
  - step: 74
    loss: 0.04855586960911751
    skipped: false
  - step: 75
    loss: 0.03238566964864731
    skipped: false
  - step: 76
    loss: 0.029165418818593025
    skipped: false
  - step: 77
    loss: 0.04475343972444534
    skipped: false
  - step: 78
    loss: 0.025266272947192192
    skipped: false
  - step: 79
    loss: 0.029476385563611984
    skipped: false
  - step: 80
    loss: 0.02202650159597397
    skipped: false
  config:
    method: asvgf
    learn:
    - alpha_color
    - alpha_moments
    - sigma_l
    - sigma_z
    - sigma_n
    - gradient_tolerance
    - history_shrink_power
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
      out: runs/tune_asvgf
      seed: 0
      checkpoint_every: 20
      val_every: 200
      log_every: 5
      tensorboard: true
      threads: 1
      init: null
      stop_after: null
