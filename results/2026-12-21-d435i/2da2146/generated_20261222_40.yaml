# generated: trolleybot scenarios generate --seed 20261222 --count 40
name: generated_s20261222
description: '40 random scenes from seed 20261222 (trolleybot scenarios generate):
  the robot anywhere facing anywhere, 1-3 trolleys 2.5-9 m away at any yaw, pillars,
  standing and walking people.'
scene:
  hall:
    size_m:
    - 19.9
    - 14.63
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
      - -7.709
      - 2.893
      yaw_deg: 180.0
    depth_m: 2.04
    width_m: 2.83
    rail_height_m: 0.9
max_sim_s: 240.0
scenarios:
- name: gen000
  robot_start:
    xy_m:
    - 6.566
    - -0.508
    yaw_deg: -131.0
  trolleys:
  - pose:
      xy_m:
      - 5.197
      - -5.208
      yaw_deg: 137.2
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - -0.103
      - 5.136
      yaw_deg: -12.6
    state: occupied
    variant: steel_blue
  people: []
  pillars: []
- name: gen001
  robot_start:
    xy_m:
    - 1.885
    - -0.16
    yaw_deg: 14.3
  trolleys:
  - pose:
      xy_m:
      - -1.812
      - 0.523
      yaw_deg: -112.1
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 8.31
      - 4.837
      yaw_deg: 111.9
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 5.387
      - 1.135
      yaw_deg: 115.5
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 6.017
      - 5.863
    - - 3.398
      - 2.076
    speed_m_s: 0.61
    height_m: 1.75
    shirt_rgba:
    - 0.8
    - 0.87
    - 0.45
    - 1.0
  - waypoints_m:
    - - -3.01
      - 2.622
    speed_m_s: 0.0
    height_m: 1.55
    shirt_rgba:
    - 0.68
    - 0.16
    - 0.5
    - 1.0
  - waypoints_m:
    - - 5.301
      - 4.838
    - - 0.069
      - 2.079
    speed_m_s: 0.71
    height_m: 1.83
    shirt_rgba:
    - 0.22
    - 0.49
    - 0.16
    - 1.0
  pillars:
  - xy_m:
    - 1.778
    - -5.54
    radius_m: 0.229
  - xy_m:
    - 0.403
    - 5.378
    radius_m: 0.265
  - xy_m:
    - 3.394
    - 0.442
    radius_m: 0.267
- name: gen002
  robot_start:
    xy_m:
    - 1.164
    - -5.57
    yaw_deg: -122.4
  trolleys:
  - pose:
      xy_m:
      - -3.606
      - -2.402
      yaw_deg: -17.5
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 3.599
      - -2.092
      yaw_deg: -85.9
    state: idle
    variant: steel_blue
  people:
  - waypoints_m:
    - - 8.742
      - 1.871
    speed_m_s: 0.0
    height_m: 1.93
    shirt_rgba:
    - 0.39
    - 0.57
    - 0.86
    - 1.0
  - waypoints_m:
    - - -2.212
      - 0.814
    speed_m_s: 0.0
    height_m: 1.89
    shirt_rgba:
    - 0.29
    - 0.31
    - 0.36
    - 1.0
  pillars:
  - xy_m:
    - 1.357
    - -0.829
    radius_m: 0.399
  - xy_m:
    - 0.476
    - 3.482
    radius_m: 0.372
- name: gen003
  robot_start:
    xy_m:
    - 1.817
    - 5.502
    yaw_deg: 62.5
  trolleys:
  - pose:
      xy_m:
      - -2.154
      - 2.105
      yaw_deg: -94.6
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - -1.575
      - -3.946
    - - 3.728
      - 1.181
    speed_m_s: 1.2
    height_m: 1.75
    shirt_rgba:
    - 0.88
    - 0.7
    - 0.23
    - 1.0
  - waypoints_m:
    - - 6.319
      - 0.522
    speed_m_s: 0.0
    height_m: 1.93
    shirt_rgba:
    - 0.15
    - 0.86
    - 0.83
    - 1.0
  pillars:
  - xy_m:
    - -3.158
    - 5.412
    radius_m: 0.203
  - xy_m:
    - -5.266
    - 1.54
    radius_m: 0.369
- name: gen004
  robot_start:
    xy_m:
    - 8.263
    - -1.25
    yaw_deg: -142.7
  trolleys:
  - pose:
      xy_m:
      - 4.645
      - 5.222
      yaw_deg: 46.5
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 6.518
      - -3.946
      yaw_deg: -143.8
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - 8.198
      - 4.82
    - - 3.801
      - -4.044
    speed_m_s: 0.64
    height_m: 1.61
    shirt_rgba:
    - 0.71
    - 0.48
    - 0.7
    - 1.0
  - waypoints_m:
    - - -4.928
      - 2.954
    speed_m_s: 0.0
    height_m: 1.82
    shirt_rgba:
    - 0.43
    - 0.7
    - 0.25
    - 1.0
  pillars:
  - xy_m:
    - -6.629
    - -3.465
    radius_m: 0.226
- name: gen005
  robot_start:
    xy_m:
    - -3.857
    - 4.568
    yaw_deg: 86.6
  trolleys:
  - pose:
      xy_m:
      - -3.317
      - -0.985
      yaw_deg: -165.2
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - 1.685
      - -1.938
    speed_m_s: 0.0
    height_m: 1.64
    shirt_rgba:
    - 0.38
    - 0.35
    - 0.88
    - 1.0
  - waypoints_m:
    - - 0.434
      - 5.679
    - - 8.014
      - 1.951
    speed_m_s: 0.61
    height_m: 1.5
    shirt_rgba:
    - 0.4
    - 0.14
    - 0.68
    - 1.0
  - waypoints_m:
    - - 0.851
      - -4.404
    speed_m_s: 0.0
    height_m: 1.66
    shirt_rgba:
    - 0.32
    - 0.34
    - 0.63
    - 1.0
  pillars:
  - xy_m:
    - -6.005
    - -5.774
    radius_m: 0.325
  - xy_m:
    - -6.28
    - -1.647
    radius_m: 0.22
  - xy_m:
    - 1.59
    - 1.092
    radius_m: 0.276
- name: gen006
  robot_start:
    xy_m:
    - 1.148
    - -0.347
    yaw_deg: -30.0
  trolleys:
  - pose:
      xy_m:
      - 3.118
      - -5.894
      yaw_deg: -60.0
    state: idle
    variant: grey_white
  people: []
  pillars:
  - xy_m:
    - -2.639
    - 2.888
    radius_m: 0.223
  - xy_m:
    - -3.299
    - 4.905
    radius_m: 0.287
  - xy_m:
    - -1.739
    - 5.135
    radius_m: 0.281
- name: gen007
  robot_start:
    xy_m:
    - -3.903
    - 4.43
    yaw_deg: -18.8
  trolleys:
  - pose:
      xy_m:
      - -2.365
      - 0.598
      yaw_deg: 30.4
    state: idle
    variant: steel_yellow
  people: []
  pillars:
  - xy_m:
    - -4.992
    - 3.323
    radius_m: 0.38
  - xy_m:
    - 3.709
    - 0.438
    radius_m: 0.336
- name: gen008
  robot_start:
    xy_m:
    - 0.304
    - -3.865
    yaw_deg: 166.1
  trolleys:
  - pose:
      xy_m:
      - -2.901
      - -0.172
      yaw_deg: 82.2
    state: idle
    variant: grey_white
  people: []
  pillars: []
- name: gen009
  robot_start:
    xy_m:
    - -7.36
    - -4.426
    yaw_deg: 110.1
  trolleys:
  - pose:
      xy_m:
      - 1.398
      - -4.527
      yaw_deg: 75.1
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - 4.424
      - -3.705
    speed_m_s: 0.0
    height_m: 1.56
    shirt_rgba:
    - 0.41
    - 0.44
    - 0.62
    - 1.0
  pillars:
  - xy_m:
    - 1.824
    - 3.109
    radius_m: 0.391
  - xy_m:
    - 5.455
    - 5.457
    radius_m: 0.264
  - xy_m:
    - 7.639
    - 1.831
    radius_m: 0.234
- name: gen010
  robot_start:
    xy_m:
    - 3.745
    - 3.179
    yaw_deg: -16.2
  trolleys:
  - pose:
      xy_m:
      - 7.886
      - 2.077
      yaw_deg: 67.0
    state: idle
    variant: steel_yellow
  people: []
  pillars:
  - xy_m:
    - -6.976
    - 6.031
    radius_m: 0.27
  - xy_m:
    - 2.772
    - 1.327
    radius_m: 0.394
  - xy_m:
    - -5.908
    - -3.654
    radius_m: 0.275
- name: gen011
  robot_start:
    xy_m:
    - -1.366
    - 3.244
    yaw_deg: -98.2
  trolleys:
  - pose:
      xy_m:
      - 5.764
      - 4.77
      yaw_deg: 29.3
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - -1.289
      - 0.167
      yaw_deg: 179.5
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -4.814
      - -3.274
      yaw_deg: -140.8
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 7.759
      - -0.738
    - - 4.89
      - -5.715
    speed_m_s: 1.18
    height_m: 1.6
    shirt_rgba:
    - 0.58
    - 0.73
    - 0.19
    - 1.0
  - waypoints_m:
    - - 3.323
      - -4.762
    - - 0.665
      - -4.562
    speed_m_s: 0.62
    height_m: 1.62
    shirt_rgba:
    - 0.8
    - 0.1
    - 0.51
    - 1.0
  pillars:
  - xy_m:
    - 2.763
    - 4.418
    radius_m: 0.359
  - xy_m:
    - -3.612
    - 3.18
    radius_m: 0.384
  - xy_m:
    - -6.383
    - -1.88
    radius_m: 0.32
- name: gen012
  robot_start:
    xy_m:
    - 2.682
    - 1.776
    yaw_deg: 41.1
  trolleys:
  - pose:
      xy_m:
      - -3.688
      - 4.002
      yaw_deg: -170.9
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -4.718
      - 5.419
    speed_m_s: 0.0
    height_m: 1.94
    shirt_rgba:
    - 0.48
    - 0.86
    - 0.68
    - 1.0
  pillars:
  - xy_m:
    - 8.73
    - 5.781
    radius_m: 0.326
- name: gen013
  robot_start:
    xy_m:
    - -3.934
    - -5.732
    yaw_deg: -88.7
  trolleys:
  - pose:
      xy_m:
      - -6.546
      - -3.774
      yaw_deg: 96.3
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -8.597
      - -4.178
      yaw_deg: 85.5
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -6.96
      - -5.659
      yaw_deg: 59.8
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - -2.959
      - 1.02
    - - 6.115
      - 0.818
    speed_m_s: 0.63
    height_m: 1.69
    shirt_rgba:
    - 0.68
    - 0.33
    - 0.41
    - 1.0
  - waypoints_m:
    - - -4.288
      - -4.178
    speed_m_s: 0.0
    height_m: 1.93
    shirt_rgba:
    - 0.31
    - 0.37
    - 0.2
    - 1.0
  - waypoints_m:
    - - -7.745
      - -1.398
    speed_m_s: 0.0
    height_m: 1.84
    shirt_rgba:
    - 0.41
    - 0.56
    - 0.11
    - 1.0
  pillars:
  - xy_m:
    - -0.49
    - 5.05
    radius_m: 0.288
- name: gen014
  robot_start:
    xy_m:
    - 3.786
    - 4.36
    yaw_deg: 147.5
  trolleys:
  - pose:
      xy_m:
      - -1.653
      - 5.075
      yaw_deg: -49.7
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 0.8
      - 4.215
      yaw_deg: -103.7
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - 1.84
      - -4.391
      yaw_deg: -148.9
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - -0.523
      - -3.857
    speed_m_s: 0.0
    height_m: 1.87
    shirt_rgba:
    - 0.57
    - 0.58
    - 0.45
    - 1.0
  pillars:
  - xy_m:
    - 6.066
    - 5.789
    radius_m: 0.239
  - xy_m:
    - 6.839
    - 2.149
    radius_m: 0.31
  - xy_m:
    - 7.918
    - -5.033
    radius_m: 0.295
- name: gen015
  robot_start:
    xy_m:
    - -0.376
    - -1.655
    yaw_deg: -20.6
  trolleys:
  - pose:
      xy_m:
      - 7.593
      - -1.795
      yaw_deg: 147.3
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 5.455
      - -0.097
      yaw_deg: -147.1
    state: idle
    variant: black_red
  people: []
  pillars:
  - xy_m:
    - -4.933
    - -6.11
    radius_m: 0.3
- name: gen016
  robot_start:
    xy_m:
    - -1.671
    - -5.999
    yaw_deg: 172.6
  trolleys:
  - pose:
      xy_m:
      - 1.745
      - -4.35
      yaw_deg: -105.0
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - -8.714
      - -5.354
      yaw_deg: 45.9
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -3.492
      - -0.707
      yaw_deg: 65.0
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - 6.994
      - -3.833
    speed_m_s: 0.0
    height_m: 1.89
    shirt_rgba:
    - 0.63
    - 0.82
    - 0.73
    - 1.0
  - waypoints_m:
    - - 7.214
      - 6.039
    speed_m_s: 0.0
    height_m: 1.59
    shirt_rgba:
    - 0.56
    - 0.48
    - 0.53
    - 1.0
  pillars:
  - xy_m:
    - 0.119
    - -0.515
    radius_m: 0.262
  - xy_m:
    - 0.885
    - 1.247
    radius_m: 0.213
  - xy_m:
    - -6.007
    - 5.485
    radius_m: 0.374
- name: gen017
  robot_start:
    xy_m:
    - 4.874
    - -1.795
    yaw_deg: 135.1
  trolleys:
  - pose:
      xy_m:
      - 2.216
      - 3.651
      yaw_deg: -97.6
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - 1.148
      - 5.344
      yaw_deg: -40.8
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 8.655
      - -4.759
      yaw_deg: 10.1
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - 6.905
      - 1.303
    - - -4.206
      - -5.596
    speed_m_s: 0.82
    height_m: 1.88
    shirt_rgba:
    - 0.67
    - 0.66
    - 0.23
    - 1.0
  - waypoints_m:
    - - -3.971
      - -0.168
    - - 2.965
      - -2.122
    speed_m_s: 0.66
    height_m: 1.58
    shirt_rgba:
    - 0.56
    - 0.33
    - 0.58
    - 1.0
  - waypoints_m:
    - - 3.03
      - 0.671
    - - 0.465
      - -3.614
    speed_m_s: 0.99
    height_m: 1.8
    shirt_rgba:
    - 0.61
    - 0.19
    - 0.78
    - 1.0
  pillars:
  - xy_m:
    - 4.479
    - 2.299
    radius_m: 0.371
  - xy_m:
    - -7.681
    - -5.393
    radius_m: 0.383
- name: gen018
  robot_start:
    xy_m:
    - 5.674
    - 5.103
    yaw_deg: -45.4
  trolleys:
  - pose:
      xy_m:
      - 1.427
      - 4.309
      yaw_deg: -63.6
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 1.173
      - -0.879
    speed_m_s: 0.0
    height_m: 1.69
    shirt_rgba:
    - 0.11
    - 0.81
    - 0.18
    - 1.0
  - waypoints_m:
    - - -6.677
      - -1.132
    speed_m_s: 0.0
    height_m: 1.58
    shirt_rgba:
    - 0.59
    - 0.46
    - 0.37
    - 1.0
  pillars:
  - xy_m:
    - 4.861
    - -2.044
    radius_m: 0.32
- name: gen019
  robot_start:
    xy_m:
    - 7.871
    - 4.196
    yaw_deg: 33.5
  trolleys:
  - pose:
      xy_m:
      - 4.425
      - 3.938
      yaw_deg: -147.5
    state: occupied
    variant: steel_yellow
  - pose:
      xy_m:
      - 6.208
      - 6.086
      yaw_deg: -168.5
    state: occupied
    variant: steel_yellow
  people: []
  pillars:
  - xy_m:
    - -2.897
    - -5.957
    radius_m: 0.231
  - xy_m:
    - 2.274
    - 3.457
    radius_m: 0.227
- name: gen020
  robot_start:
    xy_m:
    - 5.262
    - 5.716
    yaw_deg: -64.4
  trolleys:
  - pose:
      xy_m:
      - 4.557
      - 0.968
      yaw_deg: -2.6
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 2.673
      - 2.591
      yaw_deg: 173.8
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 0.082
      - 3.277
      yaw_deg: -82.3
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - -0.616
      - 0.1
    speed_m_s: 0.0
    height_m: 1.63
    shirt_rgba:
    - 0.55
    - 0.3
    - 0.41
    - 1.0
  pillars: []
- name: gen021
  robot_start:
    xy_m:
    - 1.875
    - -5.906
    yaw_deg: -146.5
  trolleys:
  - pose:
      xy_m:
      - 2.414
      - 2.814
      yaw_deg: 150.3
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - 0.098
      - 4.383
    - - 7.409
      - 4.427
    speed_m_s: 0.91
    height_m: 1.94
    shirt_rgba:
    - 0.71
    - 0.8
    - 0.61
    - 1.0
  - waypoints_m:
    - - -1.505
      - -2.555
    - - 0.058
      - -1.338
    speed_m_s: 0.97
    height_m: 1.6
    shirt_rgba:
    - 0.81
    - 0.24
    - 0.34
    - 1.0
  - waypoints_m:
    - - -4.347
      - 0.789
    - - -4.993
      - -1.807
    speed_m_s: 0.71
    height_m: 1.74
    shirt_rgba:
    - 0.81
    - 0.25
    - 0.83
    - 1.0
  pillars:
  - xy_m:
    - -3.05
    - 0.676
    radius_m: 0.255
  - xy_m:
    - -4.988
    - 5.247
    radius_m: 0.362
  - xy_m:
    - 5.471
    - -0.135
    radius_m: 0.358
- name: gen022
  robot_start:
    xy_m:
    - 2.508
    - 2.15
    yaw_deg: 133.9
  trolleys:
  - pose:
      xy_m:
      - 0.92
      - -2.524
      yaw_deg: 172.7
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - 6.148
      - -0.652
      yaw_deg: -131.1
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -3.559
      - 5.136
    - - 6.699
      - -5.809
    speed_m_s: 1.14
    height_m: 1.86
    shirt_rgba:
    - 0.55
    - 0.74
    - 0.76
    - 1.0
  - waypoints_m:
    - - -7.687
      - -3.613
    speed_m_s: 0.0
    height_m: 1.64
    shirt_rgba:
    - 0.79
    - 0.49
    - 0.65
    - 1.0
  - waypoints_m:
    - - 3.365
      - 4.738
    - - -7.242
      - -5.414
    speed_m_s: 1.04
    height_m: 1.52
    shirt_rgba:
    - 0.42
    - 0.4
    - 0.2
    - 1.0
  pillars:
  - xy_m:
    - -0.143
    - -0.77
    radius_m: 0.285
  - xy_m:
    - -4.181
    - 3.588
    radius_m: 0.313
  - xy_m:
    - 6.455
    - 3.765
    radius_m: 0.321
- name: gen023
  robot_start:
    xy_m:
    - -5.351
    - -2.476
    yaw_deg: -109.3
  trolleys:
  - pose:
      xy_m:
      - 3.338
      - -3.294
      yaw_deg: -110.6
    state: occupied
    variant: green_plastic
  people:
  - waypoints_m:
    - - -4.374
      - 3.354
    - - -8.305
      - -4.74
    speed_m_s: 0.85
    height_m: 1.94
    shirt_rgba:
    - 0.16
    - 0.82
    - 0.11
    - 1.0
  - waypoints_m:
    - - 4.794
      - -1.308
    speed_m_s: 0.0
    height_m: 1.78
    shirt_rgba:
    - 0.58
    - 0.51
    - 0.51
    - 1.0
  pillars:
  - xy_m:
    - -0.011
    - -0.877
    radius_m: 0.319
  - xy_m:
    - -2.302
    - 1.354
    radius_m: 0.237
- name: gen024
  robot_start:
    xy_m:
    - -0.17
    - 0.692
    yaw_deg: 90.1
  trolleys:
  - pose:
      xy_m:
      - -2.753
      - -0.77
      yaw_deg: -54.4
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -5.959
      - -0.189
    - - -8.366
      - -4.904
    speed_m_s: 0.69
    height_m: 1.9
    shirt_rgba:
    - 0.4
    - 0.51
    - 0.23
    - 1.0
  - waypoints_m:
    - - 2.995
      - -2.505
    - - 8.706
      - -1.906
    speed_m_s: 0.8
    height_m: 1.57
    shirt_rgba:
    - 0.19
    - 0.11
    - 0.17
    - 1.0
  - waypoints_m:
    - - 4.109
      - 5.086
    - - 8.473
      - 1.388
    speed_m_s: 0.73
    height_m: 1.93
    shirt_rgba:
    - 0.65
    - 0.3
    - 0.68
    - 1.0
  pillars: []
- name: gen025
  robot_start:
    xy_m:
    - -3.066
    - -4.821
    yaw_deg: 112.1
  trolleys:
  - pose:
      xy_m:
      - 0.045
      - -5.582
      yaw_deg: -129.5
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - -7.913
      - -4.068
      yaw_deg: 78.2
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - -3.509
      - 3.966
    speed_m_s: 0.0
    height_m: 1.68
    shirt_rgba:
    - 0.75
    - 0.55
    - 0.38
    - 1.0
  - waypoints_m:
    - - -2.19
      - -0.462
    - - 5.857
      - 4.473
    speed_m_s: 0.84
    height_m: 1.77
    shirt_rgba:
    - 0.27
    - 0.81
    - 0.61
    - 1.0
  pillars:
  - xy_m:
    - -0.175
    - -3.427
    radius_m: 0.35
- name: gen026
  robot_start:
    xy_m:
    - -3.121
    - 0.021
    yaw_deg: -146.0
  trolleys:
  - pose:
      xy_m:
      - 4.185
      - 0.929
      yaw_deg: 133.2
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - -1.237
      - -3.372
      yaw_deg: 88.7
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - 2.746
      - -3.214
      yaw_deg: -146.2
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 4.27
      - -2.054
    speed_m_s: 0.0
    height_m: 1.51
    shirt_rgba:
    - 0.82
    - 0.69
    - 0.38
    - 1.0
  pillars:
  - xy_m:
    - 3.619
    - 4.263
    radius_m: 0.362
  - xy_m:
    - 0.764
    - 2.644
    radius_m: 0.385
- name: gen027
  robot_start:
    xy_m:
    - 5.281
    - -2.648
    yaw_deg: -79.8
  trolleys:
  - pose:
      xy_m:
      - 0.327
      - -0.02
      yaw_deg: 120.1
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 6.251
      - 3.21
      yaw_deg: -64.9
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 7.87
      - -1.314
    speed_m_s: 0.0
    height_m: 1.71
    shirt_rgba:
    - 0.33
    - 0.59
    - 0.11
    - 1.0
  - waypoints_m:
    - - -0.211
      - 4.0
    - - 5.626
      - 0.686
    speed_m_s: 1.19
    height_m: 1.86
    shirt_rgba:
    - 0.57
    - 0.48
    - 0.1
    - 1.0
  - waypoints_m:
    - - 7.785
      - 2.824
    - - 8.689
      - 4.815
    speed_m_s: 0.97
    height_m: 1.78
    shirt_rgba:
    - 0.25
    - 0.71
    - 0.35
    - 1.0
  pillars: []
- name: gen028
  robot_start:
    xy_m:
    - -6.105
    - -0.341
    yaw_deg: -70.9
  trolleys:
  - pose:
      xy_m:
      - -1.391
      - -0.306
      yaw_deg: 67.9
    state: idle
    variant: green_plastic
  people:
  - waypoints_m:
    - - 2.014
      - -4.832
    - - 2.078
      - 4.934
    speed_m_s: 0.65
    height_m: 1.83
    shirt_rgba:
    - 0.8
    - 0.1
    - 0.23
    - 1.0
  pillars:
  - xy_m:
    - 6.234
    - -1.781
    radius_m: 0.251
- name: gen029
  robot_start:
    xy_m:
    - 6.206
    - -0.839
    yaw_deg: 21.8
  trolleys:
  - pose:
      xy_m:
      - 3.486
      - 0.962
      yaw_deg: -52.3
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - 7.856
      - 4.338
      yaw_deg: 41.5
    state: idle
    variant: black_red
  - pose:
      xy_m:
      - 3.381
      - 4.231
      yaw_deg: 52.7
    state: idle
    variant: black_red
  people: []
  pillars:
  - xy_m:
    - -2.246
    - 4.957
    radius_m: 0.368
  - xy_m:
    - 7.764
    - -4.959
    radius_m: 0.317
  - xy_m:
    - -0.755
    - -2.232
    radius_m: 0.313
- name: gen030
  robot_start:
    xy_m:
    - 6.582
    - 6.1
    yaw_deg: -0.1
  trolleys:
  - pose:
      xy_m:
      - 4.162
      - 4.049
      yaw_deg: 40.4
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - 8.068
      - 0.407
      yaw_deg: 37.0
    state: occupied
    variant: green_plastic
  - pose:
      xy_m:
      - 3.117
      - 5.756
      yaw_deg: -5.6
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - -6.565
      - -4.496
    speed_m_s: 0.0
    height_m: 1.9
    shirt_rgba:
    - 0.85
    - 0.86
    - 0.69
    - 1.0
  - waypoints_m:
    - - -0.656
      - 0.335
    - - 0.147
      - 3.379
    speed_m_s: 0.82
    height_m: 1.69
    shirt_rgba:
    - 0.65
    - 0.84
    - 0.11
    - 1.0
  - waypoints_m:
    - - -1.966
      - 1.62
    - - -2.212
      - -0.019
    speed_m_s: 1.03
    height_m: 1.85
    shirt_rgba:
    - 0.23
    - 0.24
    - 0.14
    - 1.0
  pillars: []
- name: gen031
  robot_start:
    xy_m:
    - -1.915
    - 4.743
    yaw_deg: -59.9
  trolleys:
  - pose:
      xy_m:
      - -5.271
      - -3.362
      yaw_deg: 164.8
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - 5.128
      - 4.664
      yaw_deg: 69.1
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 7.001
      - -0.154
    speed_m_s: 0.0
    height_m: 1.55
    shirt_rgba:
    - 0.27
    - 0.35
    - 0.28
    - 1.0
  - waypoints_m:
    - - 7.114
      - 3.911
    speed_m_s: 0.0
    height_m: 1.7
    shirt_rgba:
    - 0.44
    - 0.89
    - 0.21
    - 1.0
  pillars:
  - xy_m:
    - 0.32
    - 2.63
    radius_m: 0.222
- name: gen032
  robot_start:
    xy_m:
    - 7.948
    - -4.087
    yaw_deg: 149.1
  trolleys:
  - pose:
      xy_m:
      - 0.869
      - -2.654
      yaw_deg: -27.7
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 7.997
      - 1.4
      yaw_deg: -111.0
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 4.866
      - -4.683
      yaw_deg: 144.5
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - 2.729
      - 1.109
    - - -5.333
      - -4.869
    speed_m_s: 0.85
    height_m: 1.6
    shirt_rgba:
    - 0.41
    - 0.88
    - 0.28
    - 1.0
  pillars: []
- name: gen033
  robot_start:
    xy_m:
    - -0.481
    - 2.628
    yaw_deg: -143.3
  trolleys:
  - pose:
      xy_m:
      - -4.586
      - 1.282
      yaw_deg: -167.8
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - 4.425
      - 4.932
      yaw_deg: 152.4
    state: idle
    variant: black_red
  people:
  - waypoints_m:
    - - 2.083
      - 2.065
    - - 7.975
      - 0.913
    speed_m_s: 0.94
    height_m: 1.88
    shirt_rgba:
    - 0.78
    - 0.46
    - 0.85
    - 1.0
  - waypoints_m:
    - - -3.384
      - -4.052
    speed_m_s: 0.0
    height_m: 1.51
    shirt_rgba:
    - 0.82
    - 0.84
    - 0.58
    - 1.0
  - waypoints_m:
    - - -3.492
      - -5.955
    - - 3.994
      - -0.085
    speed_m_s: 0.72
    height_m: 1.86
    shirt_rgba:
    - 0.19
    - 0.63
    - 0.15
    - 1.0
  pillars: []
- name: gen034
  robot_start:
    xy_m:
    - -6.674
    - -1.084
    yaw_deg: -39.2
  trolleys:
  - pose:
      xy_m:
      - -4.496
      - 2.483
      yaw_deg: -118.5
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -4.585
      - -3.373
      yaw_deg: -32.4
    state: idle
    variant: steel_yellow
  - pose:
      xy_m:
      - -4.253
      - 5.481
      yaw_deg: -100.3
    state: occupied
    variant: black_red
  people:
  - waypoints_m:
    - - 2.343
      - 1.753
    - - 6.308
      - 2.231
    speed_m_s: 0.83
    height_m: 1.71
    shirt_rgba:
    - 0.69
    - 0.52
    - 0.49
    - 1.0
  pillars:
  - xy_m:
    - 7.128
    - -0.741
    radius_m: 0.348
  - xy_m:
    - -2.017
    - -0.411
    radius_m: 0.341
- name: gen035
  robot_start:
    xy_m:
    - -4.752
    - 1.831
    yaw_deg: 148.4
  trolleys:
  - pose:
      xy_m:
      - -1.459
      - 2.071
      yaw_deg: -131.7
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - -4.883
      - 6.044
      yaw_deg: -132.5
    state: occupied
    variant: steel_yellow
  people: []
  pillars:
  - xy_m:
    - 8.251
    - -2.628
    radius_m: 0.355
  - xy_m:
    - 6.463
    - -2.033
    radius_m: 0.341
- name: gen036
  robot_start:
    xy_m:
    - -3.364
    - -5.508
    yaw_deg: 18.9
  trolleys:
  - pose:
      xy_m:
      - 3.348
      - -2.726
      yaw_deg: 72.1
    state: occupied
    variant: grey_white
  - pose:
      xy_m:
      - -6.084
      - -3.266
      yaw_deg: 87.4
    state: occupied
    variant: black_red
  - pose:
      xy_m:
      - -1.073
      - -3.08
      yaw_deg: -40.2
    state: idle
    variant: grey_white
  people:
  - waypoints_m:
    - - 0.453
      - 1.563
    speed_m_s: 0.0
    height_m: 1.61
    shirt_rgba:
    - 0.15
    - 0.87
    - 0.58
    - 1.0
  - waypoints_m:
    - - -2.049
      - 2.945
    - - -0.585
      - 5.172
    speed_m_s: 0.94
    height_m: 1.88
    shirt_rgba:
    - 0.48
    - 0.12
    - 0.29
    - 1.0
  - waypoints_m:
    - - 0.203
      - -1.746
    speed_m_s: 0.0
    height_m: 1.7
    shirt_rgba:
    - 0.89
    - 0.41
    - 0.53
    - 1.0
  pillars: []
- name: gen037
  robot_start:
    xy_m:
    - -7.22
    - -2.396
    yaw_deg: 127.6
  trolleys:
  - pose:
      xy_m:
      - -2.14
      - -3.367
      yaw_deg: -80.4
    state: occupied
    variant: steel_blue
  people:
  - waypoints_m:
    - - 7.066
      - 2.542
    speed_m_s: 0.0
    height_m: 1.74
    shirt_rgba:
    - 0.31
    - 0.59
    - 0.26
    - 1.0
  pillars:
  - xy_m:
    - -7.864
    - -3.868
    radius_m: 0.385
- name: gen038
  robot_start:
    xy_m:
    - -6.431
    - -5.08
    yaw_deg: 131.3
  trolleys:
  - pose:
      xy_m:
      - 0.618
      - -1.109
      yaw_deg: 33.6
    state: idle
    variant: steel_blue
  - pose:
      xy_m:
      - -8.646
      - -3.225
      yaw_deg: 81.6
    state: idle
    variant: green_plastic
  - pose:
      xy_m:
      - -0.043
      - 0.69
      yaw_deg: -123.2
    state: idle
    variant: steel_yellow
  people:
  - waypoints_m:
    - - 5.698
      - -0.536
    speed_m_s: 0.0
    height_m: 1.59
    shirt_rgba:
    - 0.61
    - 0.11
    - 0.75
    - 1.0
  - waypoints_m:
    - - -3.849
      - 6.109
    - - 7.011
      - 4.079
    speed_m_s: 0.72
    height_m: 1.89
    shirt_rgba:
    - 0.51
    - 0.72
    - 0.68
    - 1.0
  pillars: []
- name: gen039
  robot_start:
    xy_m:
    - -2.332
    - -3.628
    yaw_deg: 178.2
  trolleys:
  - pose:
      xy_m:
      - -7.689
      - -3.261
      yaw_deg: 51.3
    state: occupied
    variant: steel_blue
  - pose:
      xy_m:
      - -4.124
      - 0.716
      yaw_deg: -165.2
    state: idle
    variant: grey_white
  - pose:
      xy_m:
      - 1.066
      - -0.452
      yaw_deg: -142.6
    state: occupied
    variant: steel_yellow
  people:
  - waypoints_m:
    - - -6.608
      - -0.449
    - - -2.736
      - 5.482
    speed_m_s: 0.7
    height_m: 1.86
    shirt_rgba:
    - 0.81
    - 0.2
    - 0.76
    - 1.0
  - waypoints_m:
    - - -6.017
      - 0.459
    - - -3.484
      - -1.672
    speed_m_s: 0.88
    height_m: 1.59
    shirt_rgba:
    - 0.55
    - 0.82
    - 0.46
    - 1.0
  pillars: []
bars:
  success_rate: 0.95
