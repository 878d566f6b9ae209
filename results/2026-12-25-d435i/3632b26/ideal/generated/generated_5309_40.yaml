# generated: trolleybot scenarios generate --seed 5309 --count 40
name: generated_s5309
description: '40 random scenes from seed 5309 (trolleybot scenarios generate): the
  robot anywhere facing anywhere, 1-3 trolleys 2.5-9 m away at any yaw, pillars, standing
  and walking people.'
scene:
  hall:
    size_m:
    - 15.89
    - 17.21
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
      - -4.036
      - -6.39
      yaw_deg: -90.0
    depth_m: 2.01
    width_m: 2.73
    rail_height_m: 0.9
max_sim_s: 240.0
scenarios:
- name: gen000
  robot_start:
    xy_m:
    - 3.58
    - -4.023
    yaw_deg: 121.6
  trolleys:
  - pose:
      xy_m:
      - 0.801
      - -2.488
      yaw_deg: 16.7
    state: idle
    variant: green_plastic
  people: []
  pillars: []
- name: gen001
  robot_start:
    xy_m:
    - 5.115
    - 6.812
    yaw_deg: 85.1
  trolleys:
  - pose:
      xy_m:
      - 2.699
      - 1.614
      yaw_deg: 70.1
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 4.218
      - -1.106
      yaw_deg: 144.9
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 5.642
      - 2.218
      yaw_deg: 155.8
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - 4.557
      - -6.948
    speed_m_s: 0.0
    height_m: 1.78
    shirt_rgba:
    - 0.62
    - 0.89
    - 0.46
    - 1.0
  - waypoints_m:
    - - 4.583
      - -2.948
    speed_m_s: 0.0
    height_m: 1.88
    shirt_rgba:
    - 0.84
    - 0.39
    - 0.22
    - 1.0
  - waypoints_m:
    - - -3.078
      - -1.555
    speed_m_s: 0.0
    height_m: 1.89
    shirt_rgba:
    - 0.25
    - 0.32
    - 0.59
    - 1.0
  pillars:
  - xy_m:
    - -2.407
    - 1.832
    radius_m: 0.349
  - xy_m:
    - 2.09
    - 5.434
    radius_m: 0.325
  - xy_m:
    - 1.049
    - 7.361
    radius_m: 0.266
- name: gen002
  robot_start:
    xy_m:
    - -5.803
    - 2.538
    yaw_deg: -71.3
  trolleys:
  - pose:
      xy_m:
      - -5.05
      - -2.712
      yaw_deg: -70.8
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 1.633
      - 1.698
      yaw_deg: 39.3
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - -0.94
      - 1.639
    - - 4.63
      - -4.18
    speed_m_s: 1.03
    height_m: 1.77
    shirt_rgba:
    - 0.29
    - 0.2
    - 0.18
    - 1.0
  - waypoints_m:
    - - -3.79
      - 1.626
    - - -0.527
      - 3.226
    speed_m_s: 0.96
    height_m: 1.54
    shirt_rgba:
    - 0.77
    - 0.22
    - 0.42
    - 1.0
  - waypoints_m:
    - - -0.853
      - -0.495
    speed_m_s: 0.0
    height_m: 1.86
    shirt_rgba:
    - 0.49
    - 0.53
    - 0.85
    - 1.0
  pillars: []
- name: gen003
  robot_start:
    xy_m:
    - -2.226
    - 5.863
    yaw_deg: 68.5
  trolleys:
  - pose:
      xy_m:
      - 6.053
      - 6.076
      yaw_deg: -95.8
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - -5.795
      - -3.803
    speed_m_s: 0.0
    height_m: 1.93
    shirt_rgba:
    - 0.69
    - 0.64
    - 0.27
    - 1.0
  pillars:
  - xy_m:
    - 2.208
    - -6.596
    radius_m: 0.285
  - xy_m:
    - 5.966
    - -4.117
    radius_m: 0.323
  - xy_m:
    - -1.252
    - 4.97
    radius_m: 0.206
- name: gen004
  robot_start:
    xy_m:
    - 1.61
    - -2.071
    yaw_deg: 116.7
  trolleys:
  - pose:
      xy_m:
      - 1.032
      - 3.242
      yaw_deg: 26.4
    state: occupied
    variant: black_red
  people: []
  pillars:
  - xy_m:
    - 4.454
    - -1.123
    radius_m: 0.221
- name: gen005
  robot_start:
    xy_m:
    - 0.843
    - -6.911
    yaw_deg: -131.0
  trolleys:
  - pose:
      xy_m:
      - -0.137
      - 0.693
      yaw_deg: 67.1
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 4.143
      - -2.354
      yaw_deg: -83.0
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - 4.276
      - -5.92
    - - -5.062
      - 2.791
    speed_m_s: 0.63
    height_m: 1.88
    shirt_rgba:
    - 0.52
    - 0.56
    - 0.52
    - 1.0
  pillars: []
- name: gen006
  robot_start:
    xy_m:
    - 0.465
    - -4.615
    yaw_deg: 149.2
  trolleys:
  - pose:
      xy_m:
      - 5.597
      - -5.567
      yaw_deg: 177.9
    state: idle
    variant: steel_blue
  people:
  - waypoints_m:
    - - 5.887
      - 5.784
    speed_m_s: 0.0
    height_m: 1.91
    shirt_rgba:
    - 0.66
    - 0.78
    - 0.12
    - 1.0
  pillars:
  - xy_m:
    - -1.698
    - -3.777
    radius_m: 0.266
  - xy_m:
    - 0.341
    - 2.43
    radius_m: 0.361
  - xy_m:
    - 0.214
    - -2.529
    radius_m: 0.224
- name: gen007
  robot_start:
    xy_m:
    - -2.029
    - 4.848
    yaw_deg: 3.0
  trolleys:
  - pose:
      xy_m:
      - -6.104
      - 5.003
      yaw_deg: -41.8
    state: idle
    variant: grey_white
  people: []
  pillars: []
- name: gen008
  robot_start:
    xy_m:
    - 2.602
    - -4.455
    yaw_deg: -61.6
  trolleys:
  - pose:
      xy_m:
      - 3.576
      - 4.174
      yaw_deg: 20.3
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -0.79
      - -2.906
      yaw_deg: -25.3
    state: idle
    variant: steel_blue
  people: []
  pillars:
  - xy_m:
    - 0.262
    - -1.546
    radius_m: 0.334
- name: gen009
  robot_start:
    xy_m:
    - 1.897
    - -2.049
    yaw_deg: -46.6
  trolleys:
  - pose:
      xy_m:
      - 2.376
      - 6.032
      yaw_deg: -71.5
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -3.379
      - 0.733
      yaw_deg: 32.8
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - 3.516
      - -4.901
      yaw_deg: -160.6
    state: occupied
    variant: green_plastic
  people: []
  pillars:
  - xy_m:
    - 2.902
    - -6.91
    radius_m: 0.378
- name: gen010
  robot_start:
    xy_m:
    - 1.231
    - 1.97
    yaw_deg: -127.6
  trolleys:
  - pose:
      xy_m:
      - 5.128
      - -3.396
      yaw_deg: -122.4
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - -6.042
      - 2.847
      yaw_deg: 158.3
    state: occupied
    variant: steel_blue
  people: []
  pillars: []
- name: gen011
  robot_start:
    xy_m:
    - 1.669
    - -4.299
    yaw_deg: 68.6
  trolleys:
  - pose:
      xy_m:
      - -4.508
      - 0.383
      yaw_deg: -95.6
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 2.056
      - 3.012
      yaw_deg: -113.0
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 1.744
      - -0.466
      yaw_deg: -127.6
    state: idle
    variant: grey_white
  people: []
  pillars:
  - xy_m:
    - -2.931
    - 4.919
    radius_m: 0.224
- name: gen012
  robot_start:
    xy_m:
    - 5.409
    - -3.621
    yaw_deg: -119.0
  trolleys:
  - pose:
      xy_m:
      - 2.833
      - -1.841
      yaw_deg: 67.5
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 1.062
      - 4.091
      yaw_deg: 175.5
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 2.105
      - 5.774
    speed_m_s: 0.0
    height_m: 1.66
    shirt_rgba:
    - 0.76
    - 0.58
    - 0.71
    - 1.0
  pillars:
  - xy_m:
    - -6.416
    - 4.559
    radius_m: 0.382
  - xy_m:
    - -1.34
    - -0.859
    radius_m: 0.373
- name: gen013
  robot_start:
    xy_m:
    - 3.181
    - 5.417
    yaw_deg: -161.4
  trolleys:
  - pose:
      xy_m:
      - -3.397
      - 7.303
      yaw_deg: 86.6
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -0.222
      - -0.315
    speed_m_s: 0.0
    height_m: 1.65
    shirt_rgba:
    - 0.64
    - 0.42
    - 0.69
    - 1.0
  - waypoints_m:
    - - -0.517
      - 2.462
    - - -1.324
      - 1.063
    speed_m_s: 0.9
    height_m: 1.56
    shirt_rgba:
    - 0.44
    - 0.86
    - 0.38
    - 1.0
  - waypoints_m:
    - - 5.587
      - -1.476
    - - -1.308
      - 5.849
    speed_m_s: 1.08
    height_m: 1.74
    shirt_rgba:
    - 0.1
    - 0.59
    - 0.87
    - 1.0
  pillars:
  - xy_m:
    - 2.645
    - -3.136
    radius_m: 0.24
- name: gen014
  robot_start:
    xy_m:
    - 3.464
    - 4.258
    yaw_deg: 122.5
  trolleys:
  - pose:
      xy_m:
      - -1.445
      - 3.722
      yaw_deg: 58.5
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - 1.075
      - -3.121
      yaw_deg: 64.1
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - -5.512
      - 3.829
      yaw_deg: 179.9
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 0.436
      - 1.856
    - - 4.816
      - 2.485
    speed_m_s: 1.09
    height_m: 1.8
    shirt_rgba:
    - 0.76
    - 0.55
    - 0.23
    - 1.0
  pillars:
  - xy_m:
    - 3.338
    - -4.807
    radius_m: 0.209
- name: gen015
  robot_start:
    xy_m:
    - 3.928
    - 2.466
    yaw_deg: -6.6
  trolleys:
  - pose:
      xy_m:
      - 3.39
      - -2.005
      yaw_deg: -46.8
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 1.799
      - 0.5
      yaw_deg: -60.8
    state: idle
    variant: green_plastic
  people: []
  pillars:
  - xy_m:
    - -1.726
    - -3.346
    radius_m: 0.241
- name: gen016
  robot_start:
    xy_m:
    - 0.731
    - -1.882
    yaw_deg: 172.0
  trolleys:
  - pose:
      xy_m:
      - 6.71
      - -5.499
      yaw_deg: -66.4
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -5.273
      - 4.217
      yaw_deg: -139.8
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 4.859
      - -3.629
      yaw_deg: 42.8
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -1.482
      - -0.431
    - - -3.567
      - 0.443
    speed_m_s: 0.93
    height_m: 1.87
    shirt_rgba:
    - 0.33
    - 0.49
    - 0.55
    - 1.0
  - waypoints_m:
    - - -0.751
      - 5.859
    - - 5.914
      - 0.178
    speed_m_s: 0.67
    height_m: 1.6
    shirt_rgba:
    - 0.75
    - 0.81
    - 0.41
    - 1.0
  pillars:
  - xy_m:
    - -0.765
    - 7.392
    radius_m: 0.395
  - xy_m:
    - -1.068
    - -2.178
    radius_m: 0.399
- name: gen017
  robot_start:
    xy_m:
    - 4.123
    - -0.213
    yaw_deg: 98.5
  trolleys:
  - pose:
      xy_m:
      - 4.716
      - -6.07
      yaw_deg: -139.1
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 6.683
      - 2.38
      yaw_deg: -8.2
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - -0.248
      - 2.0
    - - -5.457
      - 5.689
    speed_m_s: 1.16
    height_m: 1.61
    shirt_rgba:
    - 0.36
    - 0.69
    - 0.26
    - 1.0
  - waypoints_m:
    - - 5.905
      - -2.495
    - - 2.575
      - -0.864
    speed_m_s: 0.74
    height_m: 1.6
    shirt_rgba:
    - 0.41
    - 0.4
    - 0.27
    - 1.0
  pillars:
  - xy_m:
    - 6.051
    - 5.407
    radius_m: 0.297
  - xy_m:
    - -2.128
    - 0.087
    radius_m: 0.252
- name: gen018
  robot_start:
    xy_m:
    - 0.699
    - 5.875
    yaw_deg: -7.8
  trolleys:
  - pose:
      xy_m:
      - -2.757
      - 5.487
      yaw_deg: 159.3
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - -0.338
      - 2.702
      yaw_deg: 149.7
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 3.057
      - 6.752
      yaw_deg: 80.9
    state: idle
    variant: steel_yellow
  people: []
  pillars:
  - xy_m:
    - 4.024
    - 3.975
    radius_m: 0.296
- name: gen019
  robot_start:
    xy_m:
    - 1.099
    - -6.741
    yaw_deg: 14.0
  trolleys:
  - pose:
      xy_m:
      - 1.929
      - -3.405
      yaw_deg: -58.5
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 0.225
      - -4.201
      yaw_deg: 92.8
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 4.359
      - -5.099
    speed_m_s: 0.0
    height_m: 1.68
    shirt_rgba:
    - 0.4
    - 0.8
    - 0.8
    - 1.0
  pillars: []
- name: gen020
  robot_start:
    xy_m:
    - -6.243
    - 4.535
    yaw_deg: 161.8
  trolleys:
  - pose:
      xy_m:
      - -6.546
      - 0.047
      yaw_deg: -163.6
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - -4.073
      - -2.247
      yaw_deg: -163.1
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 1.215
      - -6.115
    - - 0.31
      - -2.631
    speed_m_s: 0.85
    height_m: 1.84
    shirt_rgba:
    - 0.37
    - 0.82
    - 0.84
    - 1.0
  - waypoints_m:
    - - 2.4
      - 0.111
    speed_m_s: 0.0
    height_m: 1.5
    shirt_rgba:
    - 0.8
    - 0.14
    - 0.11
    - 1.0
  - waypoints_m:
    - - -6.057
      - -2.212
    speed_m_s: 0.0
    height_m: 1.61
    shirt_rgba:
    - 0.39
    - 0.21
    - 0.18
    - 1.0
  pillars:
  - xy_m:
    - 3.862
    - 5.79
    radius_m: 0.29
  - xy_m:
    - -0.575
    - 4.779
    radius_m: 0.361
  - xy_m:
    - -1.266
    - -0.804
    radius_m: 0.384
- name: gen021
  robot_start:
    xy_m:
    - 4.653
    - -4.101
    yaw_deg: 24.9
  trolleys:
  - pose:
      xy_m:
      - -2.599
      - -0.291
      yaw_deg: -97.1
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 4.487
      - -0.04
      yaw_deg: 80.6
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 2.224
      - -6.62
      yaw_deg: -104.7
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - -3.538
      - -3.526
    - - -1.082
      - -4.316
    speed_m_s: 1.09
    height_m: 1.91
    shirt_rgba:
    - 0.79
    - 0.71
    - 0.35
    - 1.0
  - waypoints_m:
    - - 2.169
      - 1.638
    speed_m_s: 0.0
    height_m: 1.78
    shirt_rgba:
    - 0.44
    - 0.14
    - 0.18
    - 1.0
  - waypoints_m:
    - - 4.342
      - 7.183
    - - 6.188
      - 5.612
    speed_m_s: 1.11
    height_m: 1.58
    shirt_rgba:
    - 0.7
    - 0.69
    - 0.53
    - 1.0
  pillars:
  - xy_m:
    - 2.218
    - 6.998
    radius_m: 0.25
- name: gen022
  robot_start:
    xy_m:
    - 0.464
    - -5.653
    yaw_deg: 56.2
  trolleys:
  - pose:
      xy_m:
      - -4.751
      - 0.474
      yaw_deg: 117.4
    state: occupied
    variant: green_plastic
  people: []
  pillars:
  - xy_m:
    - 3.185
    - 4.652
    radius_m: 0.202
- name: gen023
  robot_start:
    xy_m:
    - 4.31
    - 4.725
    yaw_deg: 49.2
  trolleys:
  - pose:
      xy_m:
      - 0.218
      - 3.212
      yaw_deg: 30.8
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 5.528
      - 1.969
      yaw_deg: 50.2
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -0.123
      - -5.161
    - - 4.318
      - -2.013
    speed_m_s: 0.91
    height_m: 1.82
    shirt_rgba:
    - 0.7
    - 0.19
    - 0.52
    - 1.0
  - waypoints_m:
    - - -5.125
      - 2.591
    speed_m_s: 0.0
    height_m: 1.82
    shirt_rgba:
    - 0.83
    - 0.4
    - 0.88
    - 1.0
  pillars: []
- name: gen024
  robot_start:
    xy_m:
    - -6.075
    - 5.874
    yaw_deg: -11.0
  trolleys:
  - pose:
      xy_m:
      - -6.407
      - 1.711
      yaw_deg: -83.6
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - 4.193
      - 2.586
    - - 1.256
      - 1.663
    speed_m_s: 0.91
    height_m: 1.86
    shirt_rgba:
    - 0.51
    - 0.78
    - 0.67
    - 1.0
  pillars:
  - xy_m:
    - 2.98
    - -2.373
    radius_m: 0.32
  - xy_m:
    - -3.793
    - 5.134
    radius_m: 0.275
- name: gen025
  robot_start:
    xy_m:
    - -3.062
    - 5.352
    yaw_deg: 26.6
  trolleys:
  - pose:
      xy_m:
      - 2.766
      - 0.484
      yaw_deg: -61.6
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 1.937
      - 5.237
      yaw_deg: -63.3
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - -2.839
      - -2.31
      yaw_deg: 7.9
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 5.94
      - 4.556
    speed_m_s: 0.0
    height_m: 1.72
    shirt_rgba:
    - 0.79
    - 0.75
    - 0.8
    - 1.0
  - waypoints_m:
    - - 6.577
      - -2.358
    - - 0.543
      - -4.25
    speed_m_s: 0.64
    height_m: 1.59
    shirt_rgba:
    - 0.1
    - 0.8
    - 0.37
    - 1.0
  - waypoints_m:
    - - -1.125
      - 2.326
    speed_m_s: 0.0
    height_m: 1.8
    shirt_rgba:
    - 0.22
    - 0.67
    - 0.6
    - 1.0
  pillars:
  - xy_m:
    - -0.946
    - -0.139
    radius_m: 0.204
  - xy_m:
    - -2.606
    - 7.012
    radius_m: 0.343
- name: gen026
  robot_start:
    xy_m:
    - 2.518
    - -6.906
    yaw_deg: 29.2
  trolleys:
  - pose:
      xy_m:
      - 3.333
      - -2.856
      yaw_deg: -96.9
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 2.084
      - -0.056
      yaw_deg: 162.2
    state: occupied
    variant: green_plastic
  people: []
  pillars:
  - xy_m:
    - 1.186
    - 2.332
    radius_m: 0.325
  - xy_m:
    - -2.894
    - -2.475
    radius_m: 0.379
- name: gen027
  robot_start:
    xy_m:
    - -4.184
    - -1.414
    yaw_deg: -104.9
  trolleys:
  - pose:
      xy_m:
      - 2.046
      - 0.571
      yaw_deg: -40.3
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - -4.543
      - 3.231
      yaw_deg: -80.8
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - -6.38
      - 2.815
      yaw_deg: 135.2
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -6.476
      - -3.837
    speed_m_s: 0.0
    height_m: 1.9
    shirt_rgba:
    - 0.61
    - 0.2
    - 0.73
    - 1.0
  - waypoints_m:
    - - 5.818
      - -4.585
    - - 6.356
      - -3.241
    speed_m_s: 1.02
    height_m: 1.79
    shirt_rgba:
    - 0.48
    - 0.56
    - 0.26
    - 1.0
  - waypoints_m:
    - - -0.604
      - -2.55
    speed_m_s: 0.0
    height_m: 1.73
    shirt_rgba:
    - 0.71
    - 0.25
    - 0.82
    - 1.0
  pillars: []
- name: gen028
  robot_start:
    xy_m:
    - 2.991
    - 3.911
    yaw_deg: -147.5
  trolleys:
  - pose:
      xy_m:
      - 3.953
      - 6.316
      yaw_deg: -93.1
    state: idle
    variant: steel_yellow
  people: []
  pillars:
  - xy_m:
    - -4.958
    - 0.486
    radius_m: 0.338
  - xy_m:
    - 1.075
    - -0.211
    radius_m: 0.22
  - xy_m:
    - 2.854
    - 0.279
    radius_m: 0.335
- name: gen029
  robot_start:
    xy_m:
    - 3.481
    - 0.497
    yaw_deg: -108.8
  trolleys:
  - pose:
      xy_m:
      - 2.711
      - -4.623
      yaw_deg: 82.6
    state: idle
    variant: steel_blue
  people:
  - waypoints_m:
    - - 2.212
      - 2.623
    speed_m_s: 0.0
    height_m: 1.95
    shirt_rgba:
    - 0.3
    - 0.23
    - 0.6
    - 1.0
  - waypoints_m:
    - - 3.845
      - -1.953
    - - -2.459
      - 1.105
    speed_m_s: 0.83
    height_m: 1.94
    shirt_rgba:
    - 0.31
    - 0.82
    - 0.63
    - 1.0
  - waypoints_m:
    - - -1.938
      - 3.818
    - - -1.058
      - 2.262
    speed_m_s: 1.08
    height_m: 1.85
    shirt_rgba:
    - 0.66
    - 0.33
    - 0.78
    - 1.0
  pillars:
  - xy_m:
    - 0.514
    - -5.207
    radius_m: 0.249
- name: gen030
  robot_start:
    xy_m:
    - 0.043
    - 0.57
    yaw_deg: -44.5
  trolleys:
  - pose:
      xy_m:
      - -4.485
      - -1.595
      yaw_deg: 92.7
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - -1.374
      - -3.557
      yaw_deg: -47.7
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 3.988
      - 2.314
      yaw_deg: -30.0
    state: idle
    variant: steel_blue
  people:
  - waypoints_m:
    - - 6.465
      - 4.404
    speed_m_s: 0.0
    height_m: 1.85
    shirt_rgba:
    - 0.17
    - 0.55
    - 0.1
    - 1.0
  - waypoints_m:
    - - 3.51
      - -4.73
    - - 6.249
      - 2.992
    speed_m_s: 0.89
    height_m: 1.75
    shirt_rgba:
    - 0.63
    - 0.11
    - 0.56
    - 1.0
  - waypoints_m:
    - - -6.704
      - -0.228
    speed_m_s: 0.0
    height_m: 1.86
    shirt_rgba:
    - 0.85
    - 0.39
    - 0.23
    - 1.0
  pillars:
  - xy_m:
    - 6.332
    - -3.526
    radius_m: 0.365
- name: gen031
  robot_start:
    xy_m:
    - 2.586
    - 4.829
    yaw_deg: 109.0
  trolleys:
  - pose:
      xy_m:
      - 1.281
      - 0.76
      yaw_deg: -134.0
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -4.668
      - 3.636
      yaw_deg: -52.8
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 6.388
      - 0.888
      yaw_deg: -23.8
    state: idle
    variant: steel_blue
  people:
  - waypoints_m:
    - - 4.996
      - 6.825
    speed_m_s: 0.0
    height_m: 1.58
    shirt_rgba:
    - 0.41
    - 0.69
    - 0.2
    - 1.0
  - waypoints_m:
    - - -6.443
      - 5.087
    - - -6.486
      - 0.664
    speed_m_s: 0.72
    height_m: 1.67
    shirt_rgba:
    - 0.61
    - 0.6
    - 0.37
    - 1.0
  pillars:
  - xy_m:
    - -4.147
    - -1.223
    radius_m: 0.281
  - xy_m:
    - 1.171
    - -4.641
    radius_m: 0.392
- name: gen032
  robot_start:
    xy_m:
    - 6.17
    - -2.995
    yaw_deg: 165.3
  trolleys:
  - pose:
      xy_m:
      - -0.149
      - 0.879
      yaw_deg: -107.9
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 4.601
      - -4.958
      yaw_deg: -167.1
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 6.372
      - -0.408
      yaw_deg: -65.6
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - 1.922
      - 5.047
    speed_m_s: 0.0
    height_m: 1.71
    shirt_rgba:
    - 0.84
    - 0.16
    - 0.55
    - 1.0
  - waypoints_m:
    - - 4.536
      - 0.089
    speed_m_s: 0.0
    height_m: 1.61
    shirt_rgba:
    - 0.36
    - 0.72
    - 0.14
    - 1.0
  pillars: []
- name: gen033
  robot_start:
    xy_m:
    - 4.712
    - -3.802
    yaw_deg: -21.0
  trolleys:
  - pose:
      xy_m:
      - 3.15
      - -0.381
      yaw_deg: -27.3
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - 5.503
      - 7.197
    speed_m_s: 0.0
    height_m: 1.74
    shirt_rgba:
    - 0.88
    - 0.33
    - 0.79
    - 1.0
  pillars:
  - xy_m:
    - -5.891
    - -2.636
    radius_m: 0.309
- name: gen034
  robot_start:
    xy_m:
    - 2.707
    - 5.468
    yaw_deg: -98.6
  trolleys:
  - pose:
      xy_m:
      - -1.5
      - -1.406
      yaw_deg: -104.5
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 6.298
      - -1.831
      yaw_deg: -119.0
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - -4.682
      - 4.701
    - - -3.465
      - 4.393
    speed_m_s: 1.08
    height_m: 1.65
    shirt_rgba:
    - 0.88
    - 0.15
    - 0.58
    - 1.0
  - waypoints_m:
    - - 6.445
      - 0.673
    - - -1.251
      - -4.492
    speed_m_s: 0.69
    height_m: 1.52
    shirt_rgba:
    - 0.89
    - 0.8
    - 0.15
    - 1.0
  pillars: []
- name: gen035
  robot_start:
    xy_m:
    - -0.062
    - -1.716
    yaw_deg: -39.4
  trolleys:
  - pose:
      xy_m:
      - 1.913
      - -6.285
      yaw_deg: -98.5
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 5.152
      - 4.915
      yaw_deg: 16.5
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 5.059
      - -6.997
      yaw_deg: -97.1
    state: occupied
    variant: grey_white
  people:
  - waypoints_m:
    - - -1.572
      - 1.148
    speed_m_s: 0.0
    height_m: 1.78
    shirt_rgba:
    - 0.68
    - 0.6
    - 0.77
    - 1.0
  - waypoints_m:
    - - 3.776
      - 0.882
    speed_m_s: 0.0
    height_m: 1.89
    shirt_rgba:
    - 0.25
    - 0.12
    - 0.76
    - 1.0
  - waypoints_m:
    - - 2.334
      - 6.394
    - - 1.211
      - -2.078
    speed_m_s: 0.62
    height_m: 1.85
    shirt_rgba:
    - 0.2
    - 0.33
    - 0.68
    - 1.0
  pillars:
  - xy_m:
    - -3.852
    - -2.879
    radius_m: 0.284
  - xy_m:
    - 4.005
    - 2.294
    radius_m: 0.355
- name: gen036
  robot_start:
    xy_m:
    - 5.224
    - -5.916
    yaw_deg: -37.4
  trolleys:
  - pose:
      xy_m:
      - -0.861
      - -0.254
      yaw_deg: 46.2
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 3.063
      - -2.104
      yaw_deg: 107.3
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 3.51
      - 1.144
      yaw_deg: -78.0
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - 0.125
      - -2.237
    - - -4.586
      - -3.693
    speed_m_s: 0.78
    height_m: 1.69
    shirt_rgba:
    - 0.16
    - 0.43
    - 0.52
    - 1.0
  pillars: []
- name: gen037
  robot_start:
    xy_m:
    - -0.589
    - 3.18
    yaw_deg: -116.1
  trolleys:
  - pose:
      xy_m:
      - -0.27
      - -0.82
      yaw_deg: 113.6
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - -3.735
      - 1.613
      yaw_deg: 96.5
    state: idle
    variant: grey_white
  people: []
  pillars: []
- name: gen038
  robot_start:
    xy_m:
    - 5.972
    - -1.455
    yaw_deg: 162.9
  trolleys:
  - pose:
      xy_m:
      - 5.687
      - 2.962
      yaw_deg: -94.1
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 2.012
      - 5.243
      yaw_deg: 169.8
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - -2.136
      - 0.552
      yaw_deg: 65.2
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - 5.583
      - -3.66
    - - 0.002
      - -1.235
    speed_m_s: 0.83
    height_m: 1.56
    shirt_rgba:
    - 0.18
    - 0.2
    - 0.14
    - 1.0
  - waypoints_m:
    - - 6.07
      - 6.784
    speed_m_s: 0.0
    height_m: 1.68
    shirt_rgba:
    - 0.77
    - 0.87
    - 0.75
    - 1.0
  pillars:
  - xy_m:
    - 3.925
    - -0.795
    radius_m: 0.205
  - xy_m:
    - 2.413
    - -5.574
    radius_m: 0.314
- name: gen039
  robot_start:
    xy_m:
    - 2.271
    - -4.839
    yaw_deg: -153.1
  trolleys:
  - pose:
      xy_m:
      - -2.269
      - 2.518
      yaw_deg: -112.9
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 2.395
      - 2.285
      yaw_deg: -108.5
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -1.023
      - -3.479
      yaw_deg: -46.9
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -6.386
      - 1.188
    speed_m_s: 0.0
    height_m: 1.64
    shirt_rgba:
    - 0.5
    - 0.49
    - 0.15
    - 1.0
  - waypoints_m:
    - - -0.588
      - -5.747
    - - 4.077
      - -0.869
    speed_m_s: 0.84
    height_m: 1.61
    shirt_rgba:
    - 0.76
    - 0.53
    - 0.32
    - 1.0
  - waypoints_m:
    - - -4.696
      - 2.173
    - - -4.106
      - 0.199
    speed_m_s: 0.75
    height_m: 1.61
    shirt_rgba:
    - 0.6
    - 0.34
    - 0.2
    - 1.0
  pillars:
  - xy_m:
    - -5.99
    - -1.588
    radius_m: 0.339
bars:
  success_rate: 0.95
