method: svgf
params:
  alpha_color: 0.05
  alpha_moments: 0.5608633
  sigma_l: 3.363235
  sigma_z: 2.951515
  sigma_n: 15.99065
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  factor_alpha: 0.1
  factor_box_sigma: 1.044897
  symmetric_luminance_weight: true
  levels: 4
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
tuning:
  learned:
  - alpha_color
  - alpha_moments
  - factor_box_sigma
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
    factor_box_sigma:
    - 0.0
    - 15.0
  validation:
    default:
      diffuse_box_x1:
        psnr: 30.499756813049316
        ssim: 0.900402870029211
        relmse: 0.04378631082363427
        temporal: 0.014988457908233006
      glossy_gallery_x1:
        psnr: 24.469262719154358
        ssim: 0.8549360819160938
        relmse: 0.3341550463810563
        temporal: 0.026353844503561655
      mirror_glass_x1:
        psnr: 25.850488781929016
        ssim: 0.6586753278970718
        relmse: 0.12316896580159664
        temporal: 0.03185382311542829
      small_lights_x1:
        psnr: 28.047719597816467
        ssim: 0.7969332672655582
        relmse: 53.07639014150482
        temporal: 0.0200928907841444
      disocclusion_x1:
        psnr: 24.631627440452576
        ssim: 0.6937790252268314
        relmse: 0.719292301684618
        temporal: 0.03719086733957132
      light_switch_x1:
        psnr: 23.12461018562317
        ssim: 0.749764259904623
        relmse: 0.4886201189365238
        temporal: 0.02758841874698798
    tuned:
      diffuse_box_x1:
        psnr: 30.516802072525024
        ssim: 0.9011646993458271
        relmse: 0.043895809445530176
        temporal: 0.015083487766484419
      glossy_gallery_x1:
        psnr: 24.229341983795166
        ssim: 0.8530592992901802
        relmse: 0.3430042820982635
        temporal: 0.025392427916328113
      mirror_glass_x1:
        psnr: 26.178046703338623
        ssim: 0.6686922013759613
        relmse: 0.0997377447783947
        temporal: 0.03141834288835525
      small_lights_x1:
        psnr: 28.152411937713623
        ssim: 0.799311988055706
        relmse: 54.858696337090805
        temporal: 0.019640286018451057
      disocclusion_x1:
        psnr: 24.62704074382782
        ssim: 0.6936736777424812
        relmse: 0.7170666521415114
        temporal: 0.03719835914671421
      light_switch_x1:
        psnr: 22.97332787513733
        ssim: 0.7473122924566269
        relmse: 0.46849988610483706
        temporal: 0.0273172814399004
  history:
  - step: 1
    loss: 0.031147845089435577
    skipped: false
  - step: 2
    loss: 0.025536663830280304
    skipped: false
  - step: 3
    loss: 0.07122114300727844
    skipped: false
  - step: 4
    loss: 0.025473201647400856
    skipped: false
  - step: 5
    loss: 0.03177834302186966
    skipped: false
  - step: 6
    loss: 0.02192782610654831
    skipped: false
  - step: 7
    loss: 0.03110782988369465
    skipped: false
  - step: 8
    loss: 0.04364858940243721
    skipped: false
  - step: 9
    loss: 0.023161936551332474
    skipped: false
  - step: 10
    loss: 0.02631453238427639
    skipped: false
  - step: 11
    loss: 0.023637739941477776
    skipped: false
  - step: 12
    loss: 0.03121732547879219
    skipped: false
  - step: 13
    loss: 0.04967184364795685
    skipped: false
  - step: 14
    loss: 0.021986356005072594
    skipped: false
  - step: 15
    loss: 0.02838127873837948
    skipped: false
  - step: 16
    loss: 0.021951714530587196
    skipped: false
  - step: 17
    loss: 0.03238743543624878
    skipped: false
  - step: 18
    loss: 0.029204603284597397
    skipped: false
  - step: 19
    loss: 0.023155495524406433
    skipped: false
  - step: 20
    loss: 0.025043658912181854
    skipped: false
  - step: 21
    loss: 0.0316789373755455
    skipped: false
  - step: 22
    loss: 0.04370763897895813
    skipped: false
  - step: 23
    loss: 0.0610983669757843
    skipped: false
  - step: 24
    loss: 0.02578962966799736
    skipped: false
  - step: 25
    loss: 0.039085157215595245
    skipped: false
  - step: 26
    loss: 0.03078369051218033
    skipped: false
  - step: 27
    loss: 0.02659757249057293
    skipped: false
  - step: 28
    loss: 0.031070275232195854
    skipped: false
  - step: 29
    loss: 0.031047988682985306
    skipped: false
  - step: 30
    loss: 0.043123770505189896
    skipped: false
  - step: 31
    loss: 0.02158307656645775
    skipped: false
  - step: 32
    loss: 0.04242747277021408
    skipped: false
  - step: 33
    loss: 0.031019248068332672
    skipped: false
  - step: 34
    loss: 0.03067951463162899
    skipped: false
  - step: 35
    loss: 0.027891475707292557
    skipped: false
  - step: 36
    loss: 0.025478605180978775
    skipped: false
  - step: 37
    loss: 0.02785562351346016
    skipped: false
  - step: 38
    loss: 0.03062455542385578
    skipped: false
  - step: 39
    loss: 0.025400342419743538
    skipped: false
  - step: 40
    loss: 0.03025449626147747
    skipped: false
  - step: 41
    loss: 0.025813089683651924
    skipped: false
  - step: 42
    loss: 0.03087516874074936
    skipped: false
  - step: 43
    loss: 0.03115341253578663
    skipped: false
  - step: 44
    loss: 0.06114232540130615
    skipped: false
  - step: 45
    loss: 0.031108513474464417
    skipped: false
  - step: 46
    loss: 0.024916986003518105
    skipped: false
  - step: 47
    loss: 0.024160588160157204
    skipped: false
  - step: 48
    loss: 0.03024066425859928
    skipped: false
  - step: 49
    loss: 0.02938653528690338
    skipped: false
  - step: 50
    loss: 0.04951099678874016
    skipped: false
  - step: 51
    loss: 0.026259824633598328
    skipped: false
  - step: 52
    loss: 0.03905117139220238
    skipped: false
  - step: 53
    loss: 0.029232585802674294
    skipped: false
  - step: 54
    loss: 0.024518728256225586
    skipped: false
  - step: 55
    loss: 0.03010728396475315
    skipped: false
  - step: 56
    loss: 0.029256684705615044
    skipped: false
  - step: 57
    loss: 0.06102202087640762
    skipped: false
  - step: 58
    loss: 0.02556958980858326
    skipped: false
  - step: 59
    loss: 0.04328499734401703
    skipped: false
  - step: 60
    loss: 0.028197553008794785
    skipped: false
  - step: 61
    loss: 0.04013143107295036
    skipped: false
  - step: 62
    loss: 0.021924680098891258
    skipped: false
  - step: 63
    loss: 0.03006848506629467
    skipped: false
  - step: 64
    loss: 0.028932038694620132
    skipped: false
  - step: 65
    loss: 0.030051041394472122
    skipped: false
  - step: 66
    loss: 0.04289570450782776
    skipped: false
  - step: 67
    loss: 0.042881742119789124
    skipped: false
  - step: 68
    loss: 0.04323805496096611
    skipped: false
  - step: 69
    loss: 0.03037073463201523
    skipped: false
  - step: 70
    loss: 0.029121158644557
    skipped: false
  - step: 71
    loss: 0.03066154196858406
    skipped: false
  - step: 72
    loss: 0.04467618465423584
    skipped: false
  - step: 73
    loss: 0.030706875026226044
    skipped: false
  - step: 74
    loss: 0.04828584939241409
    skipped: false
  - step: 75
    loss: 0.03124586120247841
    skipped: false
  - step: 76
    loss: 0.028978142887353897
    skipped: false
  - step: 77
    loss: 0.042822565883398056
    skipped: false
  - step: 78
    loss: 0.025067230686545372
    skipped: false
  - step: 79
    loss: 0.029127689078450203
    skipped: false
  - step: 80
    loss: 0.021656932309269905
    skipped: false
  config:
    method: svgf
    learn:
    - alpha_color
    - alpha_moments
    - sigma_l
    - sigma_z
    - sigma_n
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
      out: runs/tune_svgf
      seed: 0
      checkpoint_every: 20
      val_every: 200
      log_every: 5
      tensorboard: true
      threads: 1
      init: null
      stop_after: null
