method: svgf
params:
  alpha_color: 0.05
  alpha_moments: 0.5609379
  sigma_l: 3.364552
  sigma_z: 2.915156
  sigma_n: 16.14241
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  symmetric_luminance_weight: true
  levels: 4
  feedback_level: -1
  variance_of_mean: true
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
tuning:
  learned:
  - alpha_color
  - alpha_moments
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
  validation:
    default:
      diffuse_box_x1:
        psnr: 27.153949975967407
        ssim: 0.8855384141206741
        relmse: 0.023389485315419734
        temporal: 0.017435740493237973
      glossy_gallery_x1:
        psnr: 22.66258156299591
        ssim: 0.8243013098835945
        relmse: 0.2040518606081605
        temporal: 0.04322711403171221
      mirror_glass_x1:
        psnr: 24.640189051628113
        ssim: 0.6481274850666523
        relmse: 0.11093857930973172
        temporal: 0.033701224252581596
      small_lights_x1:
        psnr: 27.856577515602112
        ssim: 0.7936194203794003
        relmse: 0.032210039207711816
        temporal: 0.020371672014395395
      disocclusion_x1:
        psnr: 18.235994577407837
        ssim: 0.5241543967276812
        relmse: 0.21868428122252226
        temporal: 0.09902227073907852
      light_switch_x1:
        psnr: 22.29611647129059
        ssim: 0.7415344230830669
        relmse: 0.3964925443287939
        temporal: 0.029456147303183872
    tuned:
      diffuse_box_x1:
        psnr: 27.1737961769104
        ssim: 0.8864122964441776
        relmse: 0.023265407187864184
        temporal: 0.017523199568192163
      glossy_gallery_x1:
        psnr: 22.507177114486694
        ssim: 0.8218137435615063
        relmse: 0.21318659745156765
        temporal: 0.04230843409895897
      mirror_glass_x1:
        psnr: 24.891648054122925
        ssim: 0.65774205327034
        relmse: 0.08747533336281776
        temporal: 0.03332019671797752
      small_lights_x1:
        psnr: 27.956775903701782
        ssim: 0.7965708188712597
        relmse: 0.029802055680193007
        temporal: 0.01989756089945634
      disocclusion_x1:
        psnr: 18.235065698623657
        ssim: 0.5242651049047709
        relmse: 0.2184700146317482
        temporal: 0.09898447841405869
      light_switch_x1:
        psnr: 22.189760446548462
        ssim: 0.7392417937517166
        relmse: 0.3783207827946171
        temporal: 0.02916464259227117
  history:
  - step: 1
    loss: 0.03136584535241127
    skipped: false
  - step: 2
    loss: 0.02654440701007843
    skipped: false
  - step: 3
    loss: 0.07231283187866211
    skipped: false
  - step: 4
    loss: 0.026486823335289955
    skipped: false
  - step: 5
    loss: 0.038358528167009354
    skipped: false
  - step: 6
    loss: 0.024392539635300636
    skipped: false
  - step: 7
    loss: 0.03809988126158714
    skipped: false
  - step: 8
    loss: 0.04510151967406273
    skipped: false
  - step: 9
    loss: 0.02745984122157097
    skipped: false
  - step: 10
    loss: 0.030365915969014168
    skipped: false
  - step: 11
    loss: 0.028021542355418205
    skipped: false
  - step: 12
    loss: 0.03380164876580238
    skipped: false
  - step: 13
    loss: 0.08684519678354263
    skipped: false
  - step: 14
    loss: 0.024468861520290375
    skipped: false
  - step: 15
    loss: 0.03246992453932762
    skipped: false
  - step: 16
    loss: 0.02444552443921566
    skipped: false
  - step: 17
    loss: 0.03961899131536484
    skipped: false
  - step: 18
    loss: 0.02968209981918335
    skipped: false
  - step: 19
    loss: 0.027453051880002022
    skipped: false
  - step: 20
    loss: 0.02745550498366356
    skipped: false
  - step: 21
    loss: 0.03184445947408676
    skipped: false
  - step: 22
    loss: 0.04512041062116623
    skipped: false
  - step: 23
    loss: 0.06217483803629875
    skipped: false
  - step: 24
    loss: 0.02682431787252426
    skipped: false
  - step: 25
    loss: 0.04815543070435524
    skipped: false
  - step: 26
    loss: 0.033415332436561584
    skipped: false
  - step: 27
    loss: 0.030921053141355515
    skipped: false
  - step: 28
    loss: 0.03771352767944336
    skipped: false
  - step: 29
    loss: 0.03769213333725929
    skipped: false
  - step: 30
    loss: 0.04456836357712746
    skipped: false
  - step: 31
    loss: 0.02408123016357422
    skipped: false
  - step: 32
    loss: 0.04731867089867592
    skipped: false
  - step: 33
    loss: 0.037664756178855896
    skipped: false
  - step: 34
    loss: 0.030845049768686295
    skipped: false
  - step: 35
    loss: 0.03200553357601166
    skipped: false
  - step: 36
    loss: 0.0264988262206316
    skipped: false
  - step: 37
    loss: 0.03197084367275238
    skipped: false
  - step: 38
    loss: 0.03079240210354328
    skipped: false
  - step: 39
    loss: 0.026424778625369072
    skipped: false
  - step: 40
    loss: 0.038998961448669434
    skipped: false
  - step: 41
    loss: 0.029938220977783203
    skipped: false
  - step: 42
    loss: 0.03753485903143883
    skipped: false
  - step: 43
    loss: 0.03361476585268974
    skipped: false
  - step: 44
    loss: 0.06220300495624542
    skipped: false
  - step: 45
    loss: 0.033579401671886444
    skipped: false
  - step: 46
    loss: 0.027317078784108162
    skipped: false
  - step: 47
    loss: 0.025508422404527664
    skipped: false
  - step: 48
    loss: 0.032887060195207596
    skipped: false
  - step: 49
    loss: 0.029722090810537338
    skipped: false
  - step: 50
    loss: 0.08678337931632996
    skipped: false
  - step: 51
    loss: 0.030580919235944748
    skipped: false
  - step: 52
    loss: 0.04816325381398201
    skipped: false
  - step: 53
    loss: 0.0378432422876358
    skipped: false
  - step: 54
    loss: 0.028828559443354607
    skipped: false
  - step: 55
    loss: 0.038877878338098526
    skipped: false
  - step: 56
    loss: 0.03786911070346832
    skipped: false
  - step: 57
    loss: 0.06208103895187378
    skipped: false
  - step: 58
    loss: 0.026615340262651443
    skipped: false
  - step: 59
    loss: 0.04471942037343979
    skipped: false
  - step: 60
    loss: 0.032024189829826355
    skipped: false
  - step: 61
    loss: 0.04996825382113457
    skipped: false
  - step: 62
    loss: 0.024425949901342392
    skipped: false
  - step: 63
    loss: 0.038842152804136276
    skipped: false
  - step: 64
    loss: 0.029393548145890236
    skipped: false
  - step: 65
    loss: 0.038826584815979004
    skipped: false
  - step: 66
    loss: 0.04436391964554787
    skipped: false
  - step: 67
    loss: 0.04434879869222641
    skipped: false
  - step: 68
    loss: 0.04467414692044258
    skipped: false
  - step: 69
    loss: 0.030470140278339386
    skipped: false
  - step: 70
    loss: 0.03773180767893791
    skipped: false
  - step: 71
    loss: 0.037343282252550125
    skipped: false
  - step: 72
    loss: 0.04988706111907959
    skipped: false
  - step: 73
    loss: 0.037396546453237534
    skipped: false
  - step: 74
    loss: 0.08611507713794708
    skipped: false
  - step: 75
    loss: 0.031394295394420624
    skipped: false
  - step: 76
    loss: 0.03731641545891762
    skipped: false
  - step: 77
    loss: 0.04428277164697647
    skipped: false
  - step: 78
    loss: 0.02609967440366745
    skipped: false
  - step: 79
    loss: 0.031767915934324265
    skipped: false
  - step: 80
    loss: 0.024162068963050842
    skipped: false
  config:
    method: svgf
    learn:
    - alpha_color
    - alpha_moments
    - sigma_l
    - sigma_z
    - sigma_n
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
      out: runs/tune_svgf
      seed: 0
      checkpoint_every: 20
      val_every: 200
      log_every: 5
      tensorboard: true
      threads: 1
      init: null
      stop_after: null
