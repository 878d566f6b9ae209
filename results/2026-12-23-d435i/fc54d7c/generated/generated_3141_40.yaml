# generated: trolleybot scenarios generate --seed 3141 --count 40
name: generated_s3141
description: '40 random scenes from seed 3141 (trolleybot scenarios generate): the
  robot anywhere facing anywhere, 1-3 trolleys 2.5-9 m away at any yaw, pillars, standing
  and walking people.'
scene:
  hall:
    size_m:
    - 14.09
    - 17.33
    wall_height_m: 4.0
    wall_thickness_m: 0.3
    floor_rgba:
    - 0.78
    - 0.76
    - 0.72
    - 1
    wall_rgba:
    - 0.88
    - 0.89
    - 0.91
    - 1
    floor_tile_m: 0.6
  corral:
    pose:
      xy_m:
      - -4.564
      - -4.692
      yaw_deg: 180.0
    depth_m: 2.28
    width_m: 2.76
    rail_height_m: 0.9
max_sim_s: 240.0
scenarios:
- name: gen000
  robot_start:
    xy_m:
    - 0.53
    - 5.335
    yaw_deg: -152.8
  trolleys:
  - pose:
      xy_m:
      - 1.749
      - 0.572
      yaw_deg: -30.6
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - -0.359
      - 1.345
    - - -3.761
      - 2.197
    speed_m_s: 0.88
    height_m: 1.61
    shirt_rgba:
    - 0.61
    - 0.2
    - 0.16
    - 1.0
  - waypoints_m:
    - - 0.425
      - -4.718
    speed_m_s: 0.0
    height_m: 1.55
    shirt_rgba:
    - 0.87
    - 0.46
    - 0.36
    - 1.0
  pillars:
  - xy_m:
    - -3.074
    - 4.527
    radius_m: 0.383
  - xy_m:
    - 5.262
    - -1.103
    radius_m: 0.2
- name: gen001
  robot_start:
    xy_m:
    - -2.407
    - 1.317
    yaw_deg: -61.2
  trolleys:
  - pose:
      xy_m:
      - -2.483
      - -7.206
      yaw_deg: 66.4
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - -3.247
      - -1.142
      yaw_deg: 50.0
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - -2.424
      - 7.249
    - - 1.552
      - -1.914
    speed_m_s: 1.09
    height_m: 1.9
    shirt_rgba:
    - 0.2
    - 0.81
    - 0.61
    - 1.0
  - waypoints_m:
    - - 5.43
      - -0.338
    speed_m_s: 0.0
    height_m: 1.69
    shirt_rgba:
    - 0.5
    - 0.48
    - 0.13
    - 1.0
  - waypoints_m:
    - - -0.435
      - 2.131
    speed_m_s: 0.0
    height_m: 1.53
    shirt_rgba:
    - 0.15
    - 0.13
    - 0.19
    - 1.0
  pillars: []
- name: gen002
  robot_start:
    xy_m:
    - 1.663
    - 4.163
    yaw_deg: 96.1
  trolleys:
  - pose:
      xy_m:
      - -5.748
      - 1.643
      yaw_deg: 126.0
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 5.049
      - 2.114
      yaw_deg: -9.1
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - -1.201
      - 1.471
      yaw_deg: 142.9
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 1.913
      - 6.132
    - - -1.294
      - 4.674
    speed_m_s: 1.03
    height_m: 1.69
    shirt_rgba:
    - 0.34
    - 0.64
    - 0.12
    - 1.0
  - waypoints_m:
    - - 2.297
      - -7.056
    speed_m_s: 0.0
    height_m: 1.59
    shirt_rgba:
    - 0.71
    - 0.24
    - 0.7
    - 1.0
  - waypoints_m:
    - - 4.681
      - 3.97
    speed_m_s: 0.0
    height_m: 1.88
    shirt_rgba:
    - 0.47
    - 0.21
    - 0.44
    - 1.0
  pillars: []
- name: gen003
  robot_start:
    xy_m:
    - -2.082
    - -1.474
    yaw_deg: 37.9
  trolleys:
  - pose:
      xy_m:
      - 3.075
      - 1.967
      yaw_deg: -13.6
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - -0.22
      - 0.743
      yaw_deg: 141.0
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 0.85
      - -2.645
      yaw_deg: 41.9
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - -1.646
      - -7.131
    speed_m_s: 0.0
    height_m: 1.87
    shirt_rgba:
    - 0.42
    - 0.34
    - 0.81
    - 1.0
  - waypoints_m:
    - - 5.228
      - -4.422
    - - 5.094
      - 4.117
    speed_m_s: 1.07
    height_m: 1.86
    shirt_rgba:
    - 0.23
    - 0.67
    - 0.65
    - 1.0
  pillars: []
- name: gen004
  robot_start:
    xy_m:
    - -1.552
    - 7.133
    yaw_deg: 120.9
  trolleys:
  - pose:
      xy_m:
      - 0.038
      - 3.669
      yaw_deg: -126.9
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - 2.302
      - -5.808
    speed_m_s: 0.0
    height_m: 1.61
    shirt_rgba:
    - 0.19
    - 0.52
    - 0.5
    - 1.0
  - waypoints_m:
    - - -0.844
      - 6.083
    - - -3.825
      - 5.377
    speed_m_s: 0.71
    height_m: 1.84
    shirt_rgba:
    - 0.69
    - 0.87
    - 0.39
    - 1.0
  - waypoints_m:
    - - 1.719
      - 4.447
    speed_m_s: 0.0
    height_m: 1.79
    shirt_rgba:
    - 0.15
    - 0.46
    - 0.52
    - 1.0
  pillars:
  - xy_m:
    - 3.837
    - -4.838
    radius_m: 0.302
  - xy_m:
    - -3.564
    - 0.546
    radius_m: 0.362
- name: gen005
  robot_start:
    xy_m:
    - -4.945
    - 6.74
    yaw_deg: 93.2
  trolleys:
  - pose:
      xy_m:
      - -2.457
      - 7.376
      yaw_deg: 178.6
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 5.301
      - 3.727
    - - 4.161
      - -5.785
    speed_m_s: 0.92
    height_m: 1.86
    shirt_rgba:
    - 0.37
    - 0.45
    - 0.67
    - 1.0
  pillars: []
- name: gen006
  robot_start:
    xy_m:
    - 5.564
    - 3.754
    yaw_deg: 84.8
  trolleys:
  - pose:
      xy_m:
      - 3.761
      - 7.036
      yaw_deg: -113.3
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - 4.428
      - 5.406
    speed_m_s: 0.0
    height_m: 1.81
    shirt_rgba:
    - 0.85
    - 0.68
    - 0.2
    - 1.0
  - waypoints_m:
    - - 1.554
      - -5.642
    - - 2.988
      - 3.715
    speed_m_s: 1.11
    height_m: 1.74
    shirt_rgba:
    - 0.22
    - 0.7
    - 0.63
    - 1.0
  - waypoints_m:
    - - -4.94
      - 7.354
    speed_m_s: 0.0
    height_m: 1.54
    shirt_rgba:
    - 0.16
    - 0.35
    - 0.37
    - 1.0
  pillars:
  - xy_m:
    - -3.79
    - 4.112
    radius_m: 0.231
- name: gen007
  robot_start:
    xy_m:
    - 4.797
    - 1.784
    yaw_deg: -96.6
  trolleys:
  - pose:
      xy_m:
      - 1.879
      - 0.566
      yaw_deg: -165.1
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - -2.09
      - 1.928
    - - -1.462
      - 4.782
    speed_m_s: 0.86
    height_m: 1.95
    shirt_rgba:
    - 0.13
    - 0.65
    - 0.29
    - 1.0
  - waypoints_m:
    - - -5.568
      - 6.671
    speed_m_s: 0.0
    height_m: 1.88
    shirt_rgba:
    - 0.54
    - 0.43
    - 0.76
    - 1.0
  - waypoints_m:
    - - -1.253
      - -5.425
    speed_m_s: 0.0
    height_m: 1.76
    shirt_rgba:
    - 0.25
    - 0.14
    - 0.52
    - 1.0
  pillars:
  - xy_m:
    - 4.753
    - -5.997
    radius_m: 0.349
  - xy_m:
    - 1.714
    - -5.943
    radius_m: 0.305
  - xy_m:
    - 4.446
    - -1.548
    radius_m: 0.292
- name: gen008
  robot_start:
    xy_m:
    - 3.393
    - -7.022
    yaw_deg: 5.7
  trolleys:
  - pose:
      xy_m:
      - -0.476
      - -3.705
      yaw_deg: -103.3
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 5.02
      - 1.821
      yaw_deg: 25.1
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 2.172
      - -2.688
      yaw_deg: -24.2
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 2.573
      - 4.48
    speed_m_s: 0.0
    height_m: 1.8
    shirt_rgba:
    - 0.48
    - 0.13
    - 0.83
    - 1.0
  pillars:
  - xy_m:
    - 3.639
    - 6.684
    radius_m: 0.38
- name: gen009
  robot_start:
    xy_m:
    - 4.779
    - 6.056
    yaw_deg: -7.1
  trolleys:
  - pose:
      xy_m:
      - 4.953
      - 1.931
      yaw_deg: 128.2
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - -0.903
      - -7.302
    - - -4.379
      - 6.69
    speed_m_s: 1.13
    height_m: 1.92
    shirt_rgba:
    - 0.65
    - 0.75
    - 0.11
    - 1.0
  - waypoints_m:
    - - -4.561
      - 1.283
    - - -5.735
      - 3.618
    speed_m_s: 1.15
    height_m: 1.77
    shirt_rgba:
    - 0.52
    - 0.73
    - 0.6
    - 1.0
  pillars:
  - xy_m:
    - 1.853
    - -6.168
    radius_m: 0.346
- name: gen010
  robot_start:
    xy_m:
    - -1.74
    - 2.821
    yaw_deg: -67.0
  trolleys:
  - pose:
      xy_m:
      - 2.071
      - 3.633
      yaw_deg: 167.8
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 2.705
      - 2.317
    - - 0.764
      - -0.765
    speed_m_s: 1.12
    height_m: 1.6
    shirt_rgba:
    - 0.77
    - 0.61
    - 0.32
    - 1.0
  - waypoints_m:
    - - -0.468
      - -1.066
    speed_m_s: 0.0
    height_m: 1.53
    shirt_rgba:
    - 0.73
    - 0.16
    - 0.11
    - 1.0
  - waypoints_m:
    - - 4.294
      - -6.584
    - - 1.88
      - -5.768
    speed_m_s: 1.09
    height_m: 1.91
    shirt_rgba:
    - 0.32
    - 0.67
    - 0.15
    - 1.0
  pillars:
  - xy_m:
    - 5.574
    - 5.292
    radius_m: 0.391
- name: gen011
  robot_start:
    xy_m:
    - 3.41
    - 6.484
    yaw_deg: -77.3
  trolleys:
  - pose:
      xy_m:
      - 3.07
      - -0.833
      yaw_deg: 138.9
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -3.773
      - 2.569
      yaw_deg: -9.9
    state: idle
    variant: black_red
  people: []
  pillars:
  - xy_m:
    - -1.151
    - -0.309
    radius_m: 0.254
- name: gen012
  robot_start:
    xy_m:
    - 2.649
    - -5.447
    yaw_deg: 152.6
  trolleys:
  - pose:
      xy_m:
      - 1.08
      - -1.754
      yaw_deg: 32.8
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 5.207
      - -4.646
      yaw_deg: 57.7
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - 2.307
      - 1.474
    - - -2.251
      - 2.78
    speed_m_s: 0.76
    height_m: 1.8
    shirt_rgba:
    - 0.41
    - 0.89
    - 0.13
    - 1.0
  pillars: []
- name: gen013
  robot_start:
    xy_m:
    - -2.745
    - 2.851
    yaw_deg: -122.8
  trolleys:
  - pose:
      xy_m:
      - -1.63
      - -0.31
      yaw_deg: 69.2
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 0.382
      - 1.189
      yaw_deg: 43.5
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -0.173
      - -4.296
    - - 0.02
      - -5.792
    speed_m_s: 1.11
    height_m: 1.84
    shirt_rgba:
    - 0.39
    - 0.85
    - 0.33
    - 1.0
  - waypoints_m:
    - - 5.242
      - 6.787
    speed_m_s: 0.0
    height_m: 1.71
    shirt_rgba:
    - 0.62
    - 0.56
    - 0.71
    - 1.0
  pillars: []
- name: gen014
  robot_start:
    xy_m:
    - -1.001
    - -6.299
    yaw_deg: -74.4
  trolleys:
  - pose:
      xy_m:
      - 2.0
      - -7.032
      yaw_deg: -140.4
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - -1.72
      - 1.436
      yaw_deg: -66.7
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - -0.413
      - 0.138
    - - 2.169
      - -0.931
    speed_m_s: 1.18
    height_m: 1.68
    shirt_rgba:
    - 0.82
    - 0.61
    - 0.4
    - 1.0
  - waypoints_m:
    - - 0.064
      - 6.265
    - - -5.517
      - 3.144
    speed_m_s: 0.87
    height_m: 1.94
    shirt_rgba:
    - 0.27
    - 0.13
    - 0.44
    - 1.0
  - waypoints_m:
    - - 0.355
      - -1.372
    speed_m_s: 0.0
    height_m: 1.61
    shirt_rgba:
    - 0.55
    - 0.78
    - 0.2
    - 1.0
  pillars:
  - xy_m:
    - 0.534
    - 4.897
    radius_m: 0.319
- name: gen015
  robot_start:
    xy_m:
    - 2.436
    - -1.055
    yaw_deg: -101.9
  trolleys:
  - pose:
      xy_m:
      - 2.56
      - 3.953
      yaw_deg: 162.9
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 0.963
      - -3.66
      yaw_deg: 135.0
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -2.226
      - -0.156
    - - -0.849
      - 5.452
    speed_m_s: 0.94
    height_m: 1.92
    shirt_rgba:
    - 0.63
    - 0.68
    - 0.62
    - 1.0
  pillars: []
- name: gen016
  robot_start:
    xy_m:
    - 4.893
    - -3.1
    yaw_deg: 151.7
  trolleys:
  - pose:
      xy_m:
      - 1.46
      - -6.253
      yaw_deg: -77.7
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - -0.114
      - -1.259
      yaw_deg: -85.3
    state: idle
    variant: steel_blue
  people: []
  pillars: []
- name: gen017
  robot_start:
    xy_m:
    - 0.052
    - 4.693
    yaw_deg: 39.9
  trolleys:
  - pose:
      xy_m:
      - 5.106
      - 3.447
      yaw_deg: -32.5
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -3.567
      - 3.154
      yaw_deg: -58.8
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - 2.967
      - 6.194
    speed_m_s: 0.0
    height_m: 1.91
    shirt_rgba:
    - 0.24
    - 0.67
    - 0.77
    - 1.0
  - waypoints_m:
    - - 0.301
      - 6.098
    - - 3.776
      - 4.545
    speed_m_s: 0.81
    height_m: 1.89
    shirt_rgba:
    - 0.54
    - 0.66
    - 0.61
    - 1.0
  pillars:
  - xy_m:
    - 1.24
    - -5.855
    radius_m: 0.236
  - xy_m:
    - -0.497
    - -7.305
    radius_m: 0.396
  - xy_m:
    - 3.339
    - 1.0
    radius_m: 0.278
- name: gen018
  robot_start:
    xy_m:
    - 2.099
    - 6.525
    yaw_deg: -63.0
  trolleys:
  - pose:
      xy_m:
      - -1.828
      - 0.133
      yaw_deg: 148.9
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 4.067
      - 0.356
      yaw_deg: 21.4
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - -1.132
      - 4.995
    - - 2.567
      - -4.921
    speed_m_s: 1.04
    height_m: 1.73
    shirt_rgba:
    - 0.35
    - 0.48
    - 0.21
    - 1.0
  pillars:
  - xy_m:
    - 5.611
    - 1.756
    radius_m: 0.27
- name: gen019
  robot_start:
    xy_m:
    - -2.937
    - 7.358
    yaw_deg: -179.8
  trolleys:
  - pose:
      xy_m:
      - 3.274
      - 2.794
      yaw_deg: 36.7
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -1.526
      - 3.223
      yaw_deg: -51.4
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - 3.594
      - 6.197
      yaw_deg: 9.5
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -1.356
      - 6.575
    speed_m_s: 0.0
    height_m: 1.74
    shirt_rgba:
    - 0.82
    - 0.2
    - 0.86
    - 1.0
  - waypoints_m:
    - - 1.362
      - -6.549
    speed_m_s: 0.0
    height_m: 1.77
    shirt_rgba:
    - 0.16
    - 0.89
    - 0.31
    - 1.0
  pillars:
  - xy_m:
    - 4.392
    - -4.265
    radius_m: 0.276
  - xy_m:
    - -0.262
    - 0.21
    radius_m: 0.285
  - xy_m:
    - -1.944
    - -0.433
    radius_m: 0.257
- name: gen020
  robot_start:
    xy_m:
    - 1.931
    - -4.274
    yaw_deg: -57.6
  trolleys:
  - pose:
      xy_m:
      - 0.066
      - 0.115
      yaw_deg: -146.7
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 1.647
      - -1.658
      yaw_deg: -6.2
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - -1.651
      - -4.2
      yaw_deg: -153.1
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -0.71
      - 5.303
    speed_m_s: 0.0
    height_m: 1.81
    shirt_rgba:
    - 0.43
    - 0.87
    - 0.3
    - 1.0
  - waypoints_m:
    - - 1.982
      - 4.223
    - - -3.106
      - 3.172
    speed_m_s: 0.95
    height_m: 1.78
    shirt_rgba:
    - 0.81
    - 0.89
    - 0.84
    - 1.0
  pillars:
  - xy_m:
    - 3.012
    - -5.786
    radius_m: 0.358
  - xy_m:
    - 3.304
    - 0.456
    radius_m: 0.236
  - xy_m:
    - 5.31
    - -4.0
    radius_m: 0.352
- name: gen021
  robot_start:
    xy_m:
    - -1.12
    - 3.859
    yaw_deg: -82.9
  trolleys:
  - pose:
      xy_m:
      - -0.266
      - -1.134
      yaw_deg: 150.0
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 2.802
      - 1.475
      yaw_deg: -13.8
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -1.047
      - 7.136
      yaw_deg: -112.6
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 2.057
      - -2.636
    speed_m_s: 0.0
    height_m: 1.72
    shirt_rgba:
    - 0.62
    - 0.35
    - 0.5
    - 1.0
  pillars:
  - xy_m:
    - 5.796
    - 5.248
    radius_m: 0.27
- name: gen022
  robot_start:
    xy_m:
    - 5.459
    - -3.083
    yaw_deg: -30.9
  trolleys:
  - pose:
      xy_m:
      - 2.229
      - -5.905
      yaw_deg: 170.0
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - -1.052
      - -5.105
    - - 5.445
      - 5.143
    speed_m_s: 1.04
    height_m: 1.71
    shirt_rgba:
    - 0.19
    - 0.88
    - 0.41
    - 1.0
  - waypoints_m:
    - - -2.748
      - -1.106
    speed_m_s: 0.0
    height_m: 1.64
    shirt_rgba:
    - 0.2
    - 0.37
    - 0.59
    - 1.0
  - waypoints_m:
    - - -0.138
      - -4.124
    speed_m_s: 0.0
    height_m: 1.71
    shirt_rgba:
    - 0.38
    - 0.32
    - 0.68
    - 1.0
  pillars:
  - xy_m:
    - 2.393
    - 6.223
    radius_m: 0.39
  - xy_m:
    - -2.824
    - 0.25
    radius_m: 0.383
  - xy_m:
    - 3.104
    - -4.447
    radius_m: 0.271
- name: gen023
  robot_start:
    xy_m:
    - -1.586
    - -5.317
    yaw_deg: 130.4
  trolleys:
  - pose:
      xy_m:
      - 1.883
      - -3.96
      yaw_deg: -73.0
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 3.494
      - -6.345
      yaw_deg: 74.4
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 3.78
      - 0.936
      yaw_deg: 136.8
    state: idle
    variant: steel_blue
  people: []
  pillars:
  - xy_m:
    - 3.203
    - -2.706
    radius_m: 0.335
  - xy_m:
    - 0.647
    - 3.637
    radius_m: 0.202
  - xy_m:
    - -1.814
    - 2.32
    radius_m: 0.275
- name: gen024
  robot_start:
    xy_m:
    - -2.184
    - 5.448
    yaw_deg: 167.0
  trolleys:
  - pose:
      xy_m:
      - 2.994
      - 4.22
      yaw_deg: -159.6
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - 5.621
      - 6.755
    - - 2.19
      - -1.963
    speed_m_s: 0.69
    height_m: 1.58
    shirt_rgba:
    - 0.25
    - 0.8
    - 0.48
    - 1.0
  pillars:
  - xy_m:
    - 3.136
    - -4.393
    radius_m: 0.233
  - xy_m:
    - 0.608
    - -0.784
    radius_m: 0.305
  - xy_m:
    - -3.44
    - -0.584
    radius_m: 0.353
- name: gen025
  robot_start:
    xy_m:
    - -1.113
    - 7.044
    yaw_deg: 43.6
  trolleys:
  - pose:
      xy_m:
      - -3.076
      - 2.912
      yaw_deg: -39.4
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 3.614
      - 4.794
      yaw_deg: 148.4
    state: idle
    variant: steel_blue
  people: []
  pillars:
  - xy_m:
    - -3.981
    - -0.709
    radius_m: 0.315
- name: gen026
  robot_start:
    xy_m:
    - -1.07
    - 3.094
    yaw_deg: -27.2
  trolleys:
  - pose:
      xy_m:
      - -1.228
      - 6.298
      yaw_deg: 134.8
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - 3.902
      - -4.113
    speed_m_s: 0.0
    height_m: 1.94
    shirt_rgba:
    - 0.18
    - 0.86
    - 0.17
    - 1.0
  pillars:
  - xy_m:
    - 0.395
    - -4.499
    radius_m: 0.316
  - xy_m:
    - -5.263
    - 0.217
    radius_m: 0.276
  - xy_m:
    - 2.443
    - -3.691
    radius_m: 0.323
- name: gen027
  robot_start:
    xy_m:
    - -0.494
    - -1.37
    yaw_deg: 130.1
  trolleys:
  - pose:
      xy_m:
      - 4.744
      - -3.103
      yaw_deg: 14.8
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -2.321
      - 6.913
    speed_m_s: 0.0
    height_m: 1.76
    shirt_rgba:
    - 0.46
    - 0.11
    - 0.19
    - 1.0
  - waypoints_m:
    - - -4.747
      - 4.459
    speed_m_s: 0.0
    height_m: 1.74
    shirt_rgba:
    - 0.59
    - 0.69
    - 0.4
    - 1.0
  - waypoints_m:
    - - 2.345
      - 3.661
    - - -1.666
      - 3.001
    speed_m_s: 1.17
    height_m: 1.92
    shirt_rgba:
    - 0.47
    - 0.63
    - 0.54
    - 1.0
  pillars: []
- name: gen028
  robot_start:
    xy_m:
    - 1.312
    - -1.205
    yaw_deg: 79.1
  trolleys:
  - pose:
      xy_m:
      - -3.541
      - 0.794
      yaw_deg: -29.3
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 1.79
      - 1.438
      yaw_deg: -122.7
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 4.116
      - -4.332
      yaw_deg: 171.5
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - 3.174
      - 1.797
    speed_m_s: 0.0
    height_m: 1.53
    shirt_rgba:
    - 0.57
    - 0.39
    - 0.11
    - 1.0
  - waypoints_m:
    - - 5.212
      - 3.142
    speed_m_s: 0.0
    height_m: 1.56
    shirt_rgba:
    - 0.35
    - 0.45
    - 0.53
    - 1.0
  pillars: []
- name: gen029
  robot_start:
    xy_m:
    - -1.357
    - 6.243
    yaw_deg: 125.2
  trolleys:
  - pose:
      xy_m:
      - -2.785
      - 3.368
      yaw_deg: -75.1
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 2.009
      - 3.645
      yaw_deg: 50.3
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 1.929
      - -5.656
    speed_m_s: 0.0
    height_m: 1.92
    shirt_rgba:
    - 0.65
    - 0.62
    - 0.51
    - 1.0
  pillars:
  - xy_m:
    - -3.703
    - -1.292
    radius_m: 0.288
  - xy_m:
    - -1.282
    - -2.683
    radius_m: 0.288
  - xy_m:
    - -3.77
    - 5.134
    radius_m: 0.229
- name: gen030
  robot_start:
    xy_m:
    - -5.518
    - -0.353
    yaw_deg: 11.4
  trolleys:
  - pose:
      xy_m:
      - -3.532
      - 3.313
      yaw_deg: 17.7
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - -2.239
      - 0.966
      yaw_deg: 51.6
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - 3.417
      - -2.569
    - - 4.011
      - 5.849
    speed_m_s: 0.8
    height_m: 1.73
    shirt_rgba:
    - 0.73
    - 0.28
    - 0.11
    - 1.0
  - waypoints_m:
    - - 2.781
      - -0.757
    speed_m_s: 0.0
    height_m: 1.81
    shirt_rgba:
    - 0.56
    - 0.41
    - 0.84
    - 1.0
  - waypoints_m:
    - - 1.801
      - 2.222
    speed_m_s: 0.0
    height_m: 1.84
    shirt_rgba:
    - 0.5
    - 0.28
    - 0.84
    - 1.0
  pillars:
  - xy_m:
    - -0.361
    - 3.749
    radius_m: 0.284
  - xy_m:
    - 0.871
    - -3.407
    radius_m: 0.284
- name: gen031
  robot_start:
    xy_m:
    - -0.217
    - -5.686
    yaw_deg: 178.8
  trolleys:
  - pose:
      xy_m:
      - 3.011
      - 1.601
      yaw_deg: 108.9
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 4.421
      - -7.1
      yaw_deg: 16.5
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 2.975
      - 6.778
    - - 4.549
      - 1.911
    speed_m_s: 0.82
    height_m: 1.74
    shirt_rgba:
    - 0.25
    - 0.7
    - 0.19
    - 1.0
  - waypoints_m:
    - - 5.654
      - 4.488
    speed_m_s: 0.0
    height_m: 1.94
    shirt_rgba:
    - 0.48
    - 0.65
    - 0.85
    - 1.0
  - waypoints_m:
    - - 3.316
      - 5.26
    - - -2.219
      - -1.877
    speed_m_s: 0.78
    height_m: 1.78
    shirt_rgba:
    - 0.7
    - 0.22
    - 0.34
    - 1.0
  pillars:
  - xy_m:
    - 3.018
    - -4.451
    radius_m: 0.227
  - xy_m:
    - 5.094
    - -3.648
    radius_m: 0.32
- name: gen032
  robot_start:
    xy_m:
    - -4.487
    - 2.765
    yaw_deg: -54.2
  trolleys:
  - pose:
      xy_m:
      - 0.484
      - 2.41
      yaw_deg: -38.1
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -3.002
      - 5.202
      yaw_deg: -77.2
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - -2.911
      - 0.618
      yaw_deg: 10.2
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - 3.199
      - -5.32
    - - 0.759
      - -1.13
    speed_m_s: 1.13
    height_m: 1.52
    shirt_rgba:
    - 0.23
    - 0.35
    - 0.7
    - 1.0
  - waypoints_m:
    - - -5.829
      - -0.135
    speed_m_s: 0.0
    height_m: 1.54
    shirt_rgba:
    - 0.57
    - 0.1
    - 0.19
    - 1.0
  - waypoints_m:
    - - 4.434
      - -4.49
    - - -1.694
      - -3.519
    speed_m_s: 0.74
    height_m: 1.54
    shirt_rgba:
    - 0.21
    - 0.4
    - 0.87
    - 1.0
  pillars: []
- name: gen033
  robot_start:
    xy_m:
    - -3.036
    - 3.68
    yaw_deg: -16.1
  trolleys:
  - pose:
      xy_m:
      - -2.205
      - -1.723
      yaw_deg: -114.4
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 2.738
      - -7.376
    - - -2.22
      - -6.907
    speed_m_s: 0.82
    height_m: 1.68
    shirt_rgba:
    - 0.31
    - 0.89
    - 0.8
    - 1.0
  - waypoints_m:
    - - -0.772
      - -1.87
    - - -1.23
      - 2.469
    speed_m_s: 0.85
    height_m: 1.82
    shirt_rgba:
    - 0.75
    - 0.23
    - 0.34
    - 1.0
  pillars: []
- name: gen034
  robot_start:
    xy_m:
    - 1.905
    - -1.527
    yaw_deg: 51.2
  trolleys:
  - pose:
      xy_m:
      - 0.336
      - -5.163
      yaw_deg: 49.4
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 4.375
      - 2.997
      yaw_deg: -29.3
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 5.038
      - -2.799
      yaw_deg: -108.1
    state: idle
    variant: green_plastic
  people: []
  pillars:
  - xy_m:
    - 3.327
    - -3.775
    radius_m: 0.231
  - xy_m:
    - 4.355
    - -1.177
    radius_m: 0.316
  - xy_m:
    - 5.484
    - -0.539
    radius_m: 0.224
- name: gen035
  robot_start:
    xy_m:
    - 3.191
    - 0.237
    yaw_deg: 139.5
  trolleys:
  - pose:
      xy_m:
      - 4.8
      - -5.062
      yaw_deg: -59.6
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 2.119
      - 5.279
      yaw_deg: -165.4
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - 2.525
      - 6.908
    speed_m_s: 0.0
    height_m: 1.85
    shirt_rgba:
    - 0.48
    - 0.12
    - 0.49
    - 1.0
  pillars: []
- name: gen036
  robot_start:
    xy_m:
    - 2.848
    - -4.146
    yaw_deg: -153.1
  trolleys:
  - pose:
      xy_m:
      - 5.518
      - -5.482
      yaw_deg: 122.0
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - 4.231
      - -1.895
      yaw_deg: 66.9
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 0.409
      - 1.127
      yaw_deg: 59.5
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - 1.401
      - -0.788
    speed_m_s: 0.0
    height_m: 1.62
    shirt_rgba:
    - 0.26
    - 0.2
    - 0.24
    - 1.0
  - waypoints_m:
    - - 0.305
      - -2.797
    - - -3.598
      - 3.782
    speed_m_s: 0.64
    height_m: 1.53
    shirt_rgba:
    - 0.22
    - 0.15
    - 0.76
    - 1.0
  pillars:
  - xy_m:
    - 2.067
    - 2.578
    radius_m: 0.263
- name: gen037
  robot_start:
    xy_m:
    - 1.659
    - -7.126
    yaw_deg: -156.0
  trolleys:
  - pose:
      xy_m:
      - 2.282
      - -4.202
      yaw_deg: -12.7
    state: idle
    variant: steel_blue
  people:
  - waypoints_m:
    - - -4.879
      - 4.555
    speed_m_s: 0.0
    height_m: 1.52
    shirt_rgba:
    - 0.72
    - 0.19
    - 0.24
    - 1.0
  - waypoints_m:
    - - 2.516
      - 7.068
    - - -1.345
      - 3.812
    speed_m_s: 0.8
    height_m: 1.62
    shirt_rgba:
    - 0.31
    - 0.3
    - 0.73
    - 1.0
  - waypoints_m:
    - - 5.368
      - 0.427
    - - -0.776
      - -2.351
    speed_m_s: 0.68
    height_m: 1.8
    shirt_rgba:
    - 0.71
    - 0.3
    - 0.14
    - 1.0
  pillars:
  - xy_m:
    - -3.848
    - -1.004
    radius_m: 0.293
  - xy_m:
    - -3.844
    - 7.266
    radius_m: 0.385
- name: gen038
  robot_start:
    xy_m:
    - -2.177
    - -0.256
    yaw_deg: 104.7
  trolleys:
  - pose:
      xy_m:
      - 1.83
      - -6.977
      yaw_deg: -29.3
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -1.472
      - 0.657
    - - -4.461
      - 4.851
    speed_m_s: 0.77
    height_m: 1.69
    shirt_rgba:
    - 0.75
    - 0.88
    - 0.68
    - 1.0
  - waypoints_m:
    - - 4.365
      - -5.634
    speed_m_s: 0.0
    height_m: 1.56
    shirt_rgba:
    - 0.13
    - 0.6
    - 0.59
    - 1.0
  - waypoints_m:
    - - 5.18
      - -3.078
    speed_m_s: 0.0
    height_m: 1.53
    shirt_rgba:
    - 0.66
    - 0.65
    - 0.36
    - 1.0
  pillars:
  - xy_m:
    - -3.685
    - 6.67
    radius_m: 0.338
  - xy_m:
    - -1.384
    - -5.803
    radius_m: 0.387
  - xy_m:
    - -4.981
    - 2.883
    radius_m: 0.395
- name: gen039
  robot_start:
    xy_m:
    - -4.561
    - 4.99
    yaw_deg: -22.6
  trolleys:
  - pose:
      xy_m:
      - -5.042
      - 0.005
      yaw_deg: 139.0
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - -4.614
      - 6.578
    - - 0.379
      - 2.813
    speed_m_s: 1.17
    height_m: 1.7
    shirt_rgba:
    - 0.43
    - 0.25
    - 0.69
    - 1.0
  - waypoints_m:
    - - -2.624
      - -6.94
    - - -2.761
      - 1.998
    speed_m_s: 1.15
    height_m: 1.79
    shirt_rgba:
    - 0.23
    - 0.22
    - 0.13
    - 1.0
  pillars:
  - xy_m:
    - -0.889
    - -6.61
    radius_m: 0.326
bars:
  success_rate: 0.95
