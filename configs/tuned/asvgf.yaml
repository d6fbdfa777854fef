method: asvgf
params:
  alpha_color: 0.05
  alpha_moments: 0.411057
  sigma_l: 3.513593
  sigma_z: 4.852787
  sigma_n: 18.1186
  depth_tolerance: 10.0
  normal_tolerance: 16.0
  symmetric_luminance_weight: true
  levels: 5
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
  validation:
    default:
      diffuse_box_x1:
        psnr: 27.162497878074646
        ssim: 0.8635322824120522
        relmse: 0.023824461561162025
        temporal: 0.020353240643938383
      glossy_gallery_x1:
        psnr: 22.865633130073547
        ssim: 0.817533615976572
        relmse: 0.15770792635157704
        temporal: 0.046690705915292105
      mirror_glass_x1:
        psnr: 24.354650139808655
        ssim: 0.6138305850327015
        relmse: 0.1292552426457405
        temporal: 0.037124838680028915
      small_lights_x1:
        psnr: 27.18732249736786
        ssim: 0.756855983287096
        relmse: 0.049363501253537834
        temporal: 0.024343785891930262
      disocclusion_x1:
        psnr: 18.3372563123703
        ssim: 0.5178611520677805
        relmse: 0.21025578398257494
        temporal: 0.09887957473595937
      light_switch_x1:
        psnr: 26.75243890285492
        ssim: 0.8082618936896324
        relmse: 0.037026723322924227
        temporal: 0.023815583437681198
    tuned:
      diffuse_box_x1:
        psnr: 27.181642055511475
        ssim: 0.8731588497757912
        relmse: 0.023426928382832557
        temporal: 0.019515828664104142
      glossy_gallery_x1:
        psnr: 22.688412308692932
        ssim: 0.8195062726736069
        relmse: 0.17622939124703407
        temporal: 0.04295402492086093
      mirror_glass_x1:
        psnr: 24.63399302959442
        ssim: 0.6296554617583752
        relmse: 0.09422097075730562
        temporal: 0.035719578216473265
      small_lights_x1:
        psnr: 27.83287274837494
        ssim: 0.7755280286073685
        relmse: 0.032631814829073846
        temporal: 0.021825664614637693
      disocclusion_x1:
        psnr: 18.335943818092346
        ssim: 0.5216342378407717
        relmse: 0.20957711525261402
        temporal: 0.0984942709406217
      light_switch_x1:
        psnr: 26.63833713531494
        ssim: 0.8139467388391495
        relmse: 0.038386198168154806
        temporal: 0.022823639586567877
  history:
  - step: 1
    loss: 0.03237755596637726
    skipped: false
  - step: 2
    loss: 0.026930199936032295
    skipped: false
  - step: 3
    loss: 0.07216737419366837
    skipped: false
  - step: 4
    loss: 0.026823047548532486
    skipped: false
  - step: 5
    loss: 0.038573555648326874
    skipped: false
  - step: 6
    loss: 0.024958984926342964
    skipped: false
  - step: 7
    loss: 0.038244280964136124
    skipped: false
  - step: 8
    loss: 0.04710164666175842
    skipped: false
  - step: 9
    loss: 0.02769842930138111
    skipped: false
  - step: 10
    loss: 0.030680187046527863
    skipped: false
  - step: 11
    loss: 0.02833314798772335
    skipped: false
  - step: 12
    loss: 0.0342002809047699
    skipped: false
  - step: 13
    loss: 0.08693542331457138
    skipped: false
  - step: 14
    loss: 0.024868417531251907
    skipped: false
  - step: 15
    loss: 0.03267835080623627
    skipped: false
  - step: 16
    loss: 0.02486361190676689
    skipped: false
  - step: 17
    loss: 0.03956621140241623
    skipped: false
  - step: 18
    loss: 0.029855430126190186
    skipped: false
  - step: 19
    loss: 0.027640700340270996
    skipped: false
  - step: 20
    loss: 0.027690697461366653
    skipped: false
  - step: 21
    loss: 0.032776184380054474
    skipped: false
  - step: 22
    loss: 0.04678088054060936
    skipped: false
  - step: 23
    loss: 0.0621320977807045
    skipped: false
  - step: 24
    loss: 0.02687160298228264
    skipped: false
  - step: 25
    loss: 0.04862377047538757
    skipped: false
  - step: 26
    loss: 0.03366861864924431
    skipped: false
  - step: 27
    loss: 0.03098229318857193
    skipped: false
  - step: 28
    loss: 0.0378517284989357
    skipped: false
  - step: 29
    loss: 0.037837859243154526
    skipped: false
  - step: 30
    loss: 0.04639910161495209
    skipped: false
  - step: 31
    loss: 0.02448863536119461
    skipped: false
  - step: 32
    loss: 0.047455038875341415
    skipped: false
  - step: 33
    loss: 0.03771882876753807
    skipped: false
  - step: 34
    loss: 0.0316506028175354
    skipped: false
  - step: 35
    loss: 0.03221841901540756
    skipped: false
  - step: 36
    loss: 0.02661222033202648
    skipped: false
  - step: 37
    loss: 0.0321924164891243
    skipped: false
  - step: 38
    loss: 0.0316050760447979
    skipped: false
  - step: 39
    loss: 0.026525534689426422
    skipped: false
  - step: 40
    loss: 0.039073627442121506
    skipped: false
  - step: 41
    loss: 0.03015761822462082
    skipped: false
  - step: 42
    loss: 0.03760099783539772
    skipped: false
  - step: 43
    loss: 0.03399192914366722
    skipped: false
  - step: 44
    loss: 0.06229868531227112
    skipped: false
  - step: 45
    loss: 0.03396730124950409
    skipped: false
  - step: 46
    loss: 0.027556000277400017
    skipped: false
  - step: 47
    loss: 0.025778159499168396
    skipped: false
  - step: 48
    loss: 0.03330797329545021
    skipped: false
  - step: 49
    loss: 0.030060812830924988
    skipped: false
  - step: 50
    loss: 0.08696635067462921
    skipped: false
  - step: 51
    loss: 0.03078390844166279
    skipped: false
  - step: 52
    loss: 0.04884296655654907
    skipped: false
  - step: 53
    loss: 0.03796781972050667
    skipped: false
  - step: 54
    loss: 0.029087316244840622
    skipped: false
  - step: 55
    loss: 0.038978781551122665
    skipped: false
  - step: 56
    loss: 0.03800128400325775
    skipped: false
  - step: 57
    loss: 0.06217259168624878
    skipped: false
  - step: 58
    loss: 0.02671794965863228
    skipped: false
  - step: 59
    loss: 0.04650349169969559
    skipped: false
  - step: 60
    loss: 0.032196152955293655
    skipped: false
  - step: 61
    loss: 0.05053533986210823
    skipped: false
  - step: 62
    loss: 0.02491610497236252
    skipped: false
  - step: 63
    loss: 0.038971059024333954
    skipped: false
  - step: 64
    loss: 0.029751526191830635
    skipped: false
  - step: 65
    loss: 0.03896057605743408
    skipped: false
  - step: 66
    loss: 0.04625050351023674
    skipped: false
  - step: 67
    loss: 0.04624535143375397
    skipped: false
  - step: 68
    loss: 0.04651428014039993
    skipped: false
  - step: 69
    loss: 0.031309470534324646
    skipped: false
  - step: 70
    loss: 0.0379183255136013
    skipped: false
  - step: 71
    loss: 0.037553299218416214
    skipped: false
  - step: 72
    loss: 0.04991466924548149
    skipped: false
  - step: 73
    loss: 0.03748771548271179
    skipped: false
  - step: 74
    loss: 0.08629880100488663
    skipped: false
  - step: 75
    loss: 0.03258613497018814
    skipped: false
  - step: 76
    loss: 0.03751561790704727
    skipped: false
  - step: 77
    loss: 0.04627174884080887
    skipped: false
  - step: 78
    loss: 0.02632419392466545
    skipped: false
  - step: 79
    loss: 0.03214744105935097
    skipped: false
  - step: 80
    loss: 0.024554826319217682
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
