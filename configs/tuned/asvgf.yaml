method: asvgf
params:
  alpha_color: 0.05
  alpha_moments: 0.1567002
  sigma_l: 4.013068
  sigma_z: 4.185425
  sigma_n: 16.99623
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  factor_alpha: 0.1
  factor_box_sigma: 1.076486
  firefly_ratio: 2.5
  firefly_sigma: 5.0
  symmetric_luminance_weight: true
  levels: 5
  feedback_level: -1
  variance_of_mean: true
  supersample_factors: true
  factors_at_output: true
  emission_minmax_box: true
  emission_surface_motion: 2.0
  emission_sample_hold: true
  emission_hold_clamp: true
  emission_restart: true
  factor_energy_radius: 32
  max_history: 32
  variance_history: 4
  spatial_filters_color: false
  spatial_variance_radius: 3
  temperature: 0.0
  use_object_id: false
  fallback_3x3: true
  history_at_sample: false
  specular_in_albedo: true
  albedo_eps: 0.001
  max_radiance: 65504.0
  gradient_tolerance: 0.02117323
  history_shrink_power: 1.139396
  gradient_iterations: 3
  forward_gradients: true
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
        psnr: 30.552496790885925
        ssim: 0.876985464245081
        relmse: 0.04374664765782654
        temporal: 0.017751041675607364
        energy: 0.9935089641971129
        halo_db: 8.714960244337117
        edge_hue: 4.6841275859358875
      glossy_gallery_x1:
        psnr: 25.37618613243103
        ssim: 0.8628422394394875
        relmse: 0.2429339971859008
        temporal: 0.027496178324023884
        energy: 0.9908951934848875
        halo_db: 7.195342448528672
        edge_hue: 4.589342055318812
      mirror_glass_x1:
        psnr: 25.487900972366333
        ssim: 0.6704210937023163
        relmse: 0.07815537136048079
        temporal: 0.03231520963211854
        energy: 0.926026810120205
        halo_db: 4.019995285360814
        edge_hue: 5.094244292886377
      small_lights_x1:
        psnr: 27.768271327018738
        ssim: 0.7754926569759846
        relmse: 88.82226127467584
        temporal: 0.02228095047175884
        energy: 0.9279394461898453
        halo_db: 10.98297780989656
        edge_hue: 5.689143362932045
      disocclusion_x1:
        psnr: 24.965147972106934
        ssim: 0.6900191605091095
        relmse: 0.6882671480998397
        temporal: 0.03646035790443421
        energy: 0.9920609043444095
        halo_db: 8.877684225790835
        edge_hue: 2.6198093248241126
      light_switch_x1:
        psnr: 28.80981993675232
        ssim: 0.8172498494386673
        relmse: 0.105011913808994
        temporal: 0.020839072267214456
        energy: 0.9606646420699955
        halo_db: 11.480491163110615
        edge_hue: 4.6977427873238575
    tuned:
      diffuse_box_x1:
        psnr: 30.657885670661926
        ssim: 0.8930292464792728
        relmse: 0.043170195538550615
        temporal: 0.015586892639597257
        energy: 0.9910671800390907
        halo_db: 8.715716236957386
        edge_hue: 4.689596769147919
      glossy_gallery_x1:
        psnr: 25.06702148914337
        ssim: 0.864929735660553
        relmse: 0.26308177737519145
        temporal: 0.023670183122158052
        energy: 0.9864971753303403
        halo_db: 6.881978339223608
        edge_hue: 4.349429668523908
      mirror_glass_x1:
        psnr: 25.7250394821167
        ssim: 0.6856068409979343
        relmse: 0.07541698217391968
        temporal: 0.03083841366072496
        energy: 0.9271111656050629
        halo_db: 4.191785076147875
        edge_hue: 5.114111634526294
      small_lights_x1:
        psnr: 28.32151997089386
        ssim: 0.798139076679945
        relmse: 88.81533730588853
        temporal: 0.019385847946008047
        energy: 0.9280934828867772
        halo_db: 11.660533243402103
        edge_hue: 5.74056331182031
      disocclusion_x1:
        psnr: 24.909019112586975
        ssim: 0.6939480304718018
        relmse: 0.6886501512490213
        temporal: 0.03634025404850642
        energy: 0.9877642059844545
        halo_db: 8.796922539295522
        edge_hue: 2.513609540497752
      light_switch_x1:
        psnr: 28.534695148468018
        ssim: 0.8235833533108234
        relmse: 0.10920716309919953
        temporal: 0.02008564615001281
        energy: 0.9614683614119409
        halo_db: 11.093881894300386
        edge_hue: 4.176360684278654
  history:
  - step: 1
    loss: 0.031752049922943115
    skipped: false
  - step: 2
    loss: 0.02709782123565674
    skipped: false
  - step: 3
    loss: 0.02868700586259365
    skipped: false
  - step: 4
    loss: 0.026903877034783363
    skipped: false
  - step: 5
    loss: 0.033814720809459686
    skipped: false
  - step: 6
    loss: 0.02315877005457878
    skipped: false
  - step: 7
    loss: 0.03291633725166321
    skipped: false
  - step: 8
    loss: 0.04458616301417351
    skipped: false
  - step: 9
    loss: 0.02304665744304657
    skipped: false
  - step: 10
    loss: 0.027264680713415146
    skipped: false
  - step: 11
    loss: 0.02326212264597416
    skipped: false
  - step: 12
    loss: 0.03317972272634506
    skipped: false
  - step: 13
    loss: 0.046805910766124725
    skipped: false
  - step: 14
    loss: 0.022903701290488243
    skipped: false
  - step: 15
    loss: 0.02958367019891739
    skipped: false
  - step: 16
    loss: 0.022871224209666252
    skipped: false
  - step: 17
    loss: 0.03257714956998825
    skipped: false
  - step: 18
    loss: 0.03002939373254776
    skipped: false
  - step: 19
    loss: 0.02289431169629097
    skipped: false
  - step: 20
    loss: 0.02371981553733349
    skipped: false
  - step: 21
    loss: 0.03095385804772377
    skipped: false
  - step: 22
    loss: 0.04421193152666092
    skipped: false
  - step: 23
    loss: 0.026614680886268616
    skipped: false
  - step: 24
    loss: 0.0258797537535429
    skipped: false
  - step: 25
    loss: 0.038039594888687134
    skipped: false
  - step: 26
    loss: 0.031537048518657684
    skipped: false
  - step: 27
    loss: 0.02676708810031414
    skipped: false
  - step: 28
    loss: 0.03196732699871063
    skipped: false
  - step: 29
    loss: 0.03190838545560837
    skipped: false
  - step: 30
    loss: 0.044065896421670914
    skipped: false
  - step: 31
    loss: 0.022182779386639595
    skipped: false
  - step: 32
    loss: 0.03933855891227722
    skipped: false
  - step: 33
    loss: 0.03133346140384674
    skipped: false
  - step: 34
    loss: 0.030358344316482544
    skipped: false
  - step: 35
    loss: 0.028055287897586823
    skipped: false
  - step: 36
    loss: 0.025649432092905045
    skipped: false
  - step: 37
    loss: 0.027937430888414383
    skipped: false
  - step: 38
    loss: 0.03024829365313053
    skipped: false
  - step: 39
    loss: 0.0255205687135458
    skipped: false
  - step: 40
    loss: 0.030780546367168427
    skipped: false
  - step: 41
    loss: 0.025934334844350815
    skipped: false
  - step: 42
    loss: 0.031069530174136162
    skipped: false
  - step: 43
    loss: 0.03157102316617966
    skipped: false
  - step: 44
    loss: 0.0264951940625906
    skipped: false
  - step: 45
    loss: 0.03146406263113022
    skipped: false
  - step: 46
    loss: 0.023516958579421043
    skipped: false
  - step: 47
    loss: 0.02399589493870735
    skipped: false
  - step: 48
    loss: 0.030060017481446266
    skipped: false
  - step: 49
    loss: 0.029450571164488792
    skipped: false
  - step: 50
    loss: 0.04713648557662964
    skipped: false
  - step: 51
    loss: 0.026254110038280487
    skipped: false
  - step: 52
    loss: 0.03819470852613449
    skipped: false
  - step: 53
    loss: 0.029422704130411148
    skipped: false
  - step: 54
    loss: 0.02386735938489437
    skipped: false
  - step: 55
    loss: 0.03027445822954178
    skipped: false
  - step: 56
    loss: 0.02939138188958168
    skipped: false
  - step: 57
    loss: 0.026502106338739395
    skipped: false
  - step: 58
    loss: 0.025292521342635155
    skipped: false
  - step: 59
    loss: 0.04391510784626007
    skipped: false
  - step: 60
    loss: 0.02729419432580471
    skipped: false
  - step: 61
    loss: 0.03898574411869049
    skipped: false
  - step: 62
    loss: 0.022586222738027573
    skipped: false
  - step: 63
    loss: 0.030162010341882706
    skipped: false
  - step: 64
    loss: 0.029081232845783234
    skipped: false
  - step: 65
    loss: 0.030137185007333755
    skipped: false
  - step: 66
    loss: 0.04393438249826431
    skipped: false
  - step: 67
    loss: 0.043930765241384506
    skipped: false
  - step: 68
    loss: 0.043936315923929214
    skipped: false
  - step: 69
    loss: 0.030633028596639633
    skipped: false
  - step: 70
    loss: 0.029247798025608063
    skipped: false
  - step: 71
    loss: 0.030906058847904205
    skipped: false
  - step: 72
    loss: 0.03936797380447388
    skipped: false
  - step: 73
    loss: 0.030632972717285156
    skipped: false
  - step: 74
    loss: 0.046399280428886414
    skipped: false
  - step: 75
    loss: 0.03035113960504532
    skipped: false
  - step: 76
    loss: 0.029106181114912033
    skipped: false
  - step: 77
    loss: 0.04387586563825607
    skipped: false
  - step: 78
    loss: 0.024985823780298233
    skipped: false
  - step: 79
    loss: 0.028965415433049202
    skipped: false
  - step: 80
    loss: 0.022070160135626793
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
      out: runs/tune_asvgf
      seed: 0
      checkpoint_every: 20
      val_every: 200
      log_every: 5
      tensorboard: true
      threads: 1
      init: null
      stop_after: null
