# People between the robot and the trolley, standing and walking. The robot starts 5 m from the
# trolley, looking at it; each scenario repeats with the trolley turned every 60 deg.
name: occlusion
description: >
  People between the robot and the trolley, standing and walking, in a 20 x 14 m hall; the
  trolley 5 m ahead of the robot at six yaws (every 60 deg).
scene:
  hall: {size_m: [20.0, 14.0], wall_height_m: 4.0, wall_thickness_m: 0.3, floor_rgba: [0.78, 0.76, 0.72, 1], wall_rgba: [0.88, 0.89, 0.91, 1], floor_tile_m: 0.6}
  corral: {pose: {xy_m: [7.0, -5.0], yaw_deg: 0.0}, depth_m: 2.0, width_m: 2.0, rail_height_m: 0.9}
max_sim_s: 180.0
scenarios:
  - name: standing_on_line
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_blue}]
    people: [{waypoints_m: [[-2.5, 0.0]], speed_m_s: 0.0, height_m: 1.75, shirt_rgba: [0.20, 0.30, 0.60, 1]}]
    target_yaws_deg: [0, 60, 120, 180, 240, 300]
  - name: standing_beside_line
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: occupied, variant: steel_yellow}]
    people: [{waypoints_m: [[-2.0, 0.45]], speed_m_s: 0.0, height_m: 1.68, shirt_rgba: [0.70, 0.20, 0.20, 1]}]
    target_yaws_deg: [0, 60, 120, 180, 240, 300]
  # at yaw 300 this person stands 0.54 m behind the trolley's rear, 0.19 m off its axis: where the
  # docked robot would be. No dock is possible; the right outcome is the trolley given up untouched.
  - name: standing_by_the_trolley
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: black_red}]
    people: [{waypoints_m: [[-0.3, 0.9]], speed_m_s: 0.0, height_m: 1.82, shirt_rgba: [0.25, 0.55, 0.30, 1]}]
    target_yaws_deg: [0, 60, 120, 180, 240, 300]
  - name: walking_across
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_blue}]
    people: [{waypoints_m: [[-2.5, -3.0], [-2.5, 3.0]], speed_m_s: 0.9, height_m: 1.75, shirt_rgba: [0.55, 0.45, 0.20, 1]}]
    target_yaws_deg: [0, 60, 120, 180, 240, 300]
  - name: walking_along
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: occupied, variant: black_red}]
    people: [{waypoints_m: [[-4.0, 0.8], [1.5, 0.8]], speed_m_s: 0.7, height_m: 1.70, shirt_rgba: [0.20, 0.50, 0.55, 1]}]
    target_yaws_deg: [0, 60, 120, 180, 240, 300]
  - name: crowd_of_three
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_yellow}]
    people:
      - {waypoints_m: [[-2.8, -0.3]], speed_m_s: 0.0, height_m: 1.65, shirt_rgba: [0.60, 0.25, 0.50, 1]}
      - {waypoints_m: [[-1.5, -2.5], [-1.5, 2.5]], speed_m_s: 0.8, height_m: 1.80, shirt_rgba: [0.30, 0.30, 0.30, 1]}
      - {waypoints_m: [[1.2, 1.5], [-3.5, 1.5]], speed_m_s: 0.6, height_m: 1.72, shirt_rgba: [0.80, 0.60, 0.20, 1]}
    target_yaws_deg: [0, 60, 120, 180, 240, 300]
bars: {success_rate: 0.95}
ci: [walking_across_yaw000, standing_on_line_yaw000]
