# Several trolleys close together, and pillars. The robot docks to whichever trolley it takes
# first (the nearest); every run ends at the first grasp that holds.
name: clutter
description: >
  Several trolleys close together (side by side, in a row, nose to tail) and pillars next to
  them, in a 20 x 14 m hall; two seeds each.
scene:
  hall: {size_m: [20.0, 14.0], wall_height_m: 4.0, wall_thickness_m: 0.3, floor_rgba: [0.78, 0.76, 0.72, 1], wall_rgba: [0.88, 0.89, 0.91, 1], floor_tile_m: 0.6}
  corral: {pose: {xy_m: [7.0, -5.0], yaw_deg: 0.0}, depth_m: 2.0, width_m: 2.0, rail_height_m: 0.9}
max_sim_s: 180.0
scenarios:
  - name: pair_side_by_side
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys:
      - {pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_blue}
      - {pose: {xy_m: [0.0, 0.75], yaw_deg: 0.0}, state: idle, variant: steel_yellow}
    seeds: 2
  - name: pair_side_by_side_turned
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys:
      - {pose: {xy_m: [0.0, 0.0], yaw_deg: 60.0}, state: occupied, variant: black_red}
      - {pose: {xy_m: [0.35, -0.65], yaw_deg: 60.0}, state: idle, variant: steel_blue}
    seeds: 2
  - name: row_of_three
    robot_start: {xy_m: [-5.0, 1.0], yaw_deg: 0.0}
    trolleys:
      - {pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_yellow}
      - {pose: {xy_m: [0.0, 0.75], yaw_deg: 0.0}, state: idle, variant: black_red}
      - {pose: {xy_m: [0.0, 1.5], yaw_deg: 0.0}, state: occupied, variant: steel_blue}
    seeds: 2
  - name: nose_to_tail
    robot_start: {xy_m: [-5.0, -2.0], yaw_deg: 20.0}
    trolleys:
      - {pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: black_red}
      - {pose: {xy_m: [1.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_yellow}
    seeds: 2
  - name: beside_a_pillar
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: steel_blue}]
    pillars: [{xy_m: [0.0, 0.75], radius_m: 0.35}]
    seeds: 2
  - name: between_pillars
    robot_start: {xy_m: [-5.0, 1.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 180.0}, state: occupied, variant: steel_yellow}]
    pillars: [{xy_m: [0.0, 0.8], radius_m: 0.35}, {xy_m: [0.0, -0.8], radius_m: 0.35}]
    seeds: 2
  - name: pillar_on_the_way
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys: [{pose: {xy_m: [0.0, 0.0], yaw_deg: 0.0}, state: idle, variant: black_red}]
    pillars: [{xy_m: [-2.5, 0.0], radius_m: 0.35}]
    seeds: 2
  - name: three_and_a_pillar
    robot_start: {xy_m: [-5.0, 0.0], yaw_deg: 0.0}
    trolleys:
      - {pose: {xy_m: [0.0, 0.0], yaw_deg: 30.0}, state: idle, variant: steel_blue}
      - {pose: {xy_m: [0.5, 1.2], yaw_deg: -60.0}, state: occupied, variant: steel_yellow}
      - {pose: {xy_m: [1.4, -0.8], yaw_deg: 120.0}, state: idle, variant: black_red}
    pillars: [{xy_m: [1.6, 0.6], radius_m: 0.35}]
    seeds: 2
ci: [beside_a_pillar_s0]
