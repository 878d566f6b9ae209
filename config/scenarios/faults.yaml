# What goes wrong on the way: camera dropouts, a trolley nudged while the robot approaches it,
# odometry that drifts (a wheel's radius off by 1-2 %), a person stepping into the path. The
# executive is never told; each scenario repeats with the trolley at three yaws.
name: faults
description: >
  Perception dropouts, a nudged trolley, odometry drift and a person stepping into the path, in
  a 20 x 14 m hall; the trolley 5-6 m from the robot at three yaws.
scene:
  hall: {size_m: [20.0, 14.0], wall_height_m: 4.0, wall_thickness_m: 0.3, floor_rgba: [0.78, 0.76, 0.72, 1], wall_rgba: [0.88, 0.89, 0.91, 1], floor_tile_m: 0.6}
  corral: {pose: {xy_m: [7.0, -5.0], yaw_deg: 0.0}, depth_m: 2.0, width_m: 2.0, rail_height_m: 0.9}
max_sim_s: 180.0
scenarios:
  - name: dropouts
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.5, 0.5], yaw_deg: 0.0}, state: idle, variant: steel_blue}]
    faults: {dropouts: [{start_s: 4.0, duration_s: 1.0}, {start_s: 16.0, duration_s: 1.0}, {start_s: 26.0, duration_s: 1.0}, {start_s: 32.0, duration_s: 1.0}]}
    target_yaws_deg: [0, 120, 240]
  - name: nudged_trolley
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.5, 0.0], yaw_deg: 0.0}, state: occupied, variant: steel_yellow}]
    faults: {nudge: {after_s: 3.0, dx_m: 0.3, dy_m: 0.4, dyaw_deg: 25.0}}
    target_yaws_deg: [0, 120, 240]
  - name: odometry_drift_left
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [1.0, -0.5], yaw_deg: 0.0}, state: idle, variant: black_red}]
    faults: {odometry_scale: [1.01, 1.0]}
    target_yaws_deg: [0, 120, 240]
  - name: odometry_drift_right
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [1.0, 0.5], yaw_deg: 0.0}, state: idle, variant: steel_blue}]
    faults: {odometry_scale: [1.0, 1.02]}
    target_yaws_deg: [0, 120, 240]
  - name: odometry_scale_both
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.5, 0.0], yaw_deg: 0.0}, state: occupied, variant: black_red}]
    faults: {odometry_scale: [0.98, 0.98]}
    target_yaws_deg: [0, 120, 240]
  - name: person_steps_in
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.5, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_yellow}]
    people: [{waypoints_m: [[-3.0, 4.0]], speed_m_s: 0.0, height_m: 1.75, shirt_rgba: [0.20, 0.30, 0.60, 1]}]
    faults: {person: {index: 0, after_s: 3.0, ahead_m: 1.2, hold_s: 6.0}}
    target_yaws_deg: [0, 120, 240]
ci: [odometry_drift_right_yaw000]  # the nudge, dropouts and a person stepping in are tests/e2e/test_mission.py
