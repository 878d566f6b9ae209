# Default airport hall: 20 x 14 m, map origin at its centre, x east, y north.
name: default
hall:
  size_m: [20.0, 14.0]
  wall_height_m: 4.0
  wall_thickness_m: 0.3
  floor_rgba: [0.78, 0.76, 0.72, 1]
  wall_rgba: [0.88, 0.89, 0.91, 1]
  floor_tile_m: 0.6
pillars:
  - {xy_m: [-3.0,  3.0], radius_m: 0.35}
  - {xy_m: [-3.0, -3.0], radius_m: 0.35}
  - {xy_m: [ 3.0,  3.0], radius_m: 0.35}
  - {xy_m: [ 3.0, -3.0], radius_m: 0.35}
benches:
  - {pose: {xy_m: [0.0,  5.8], yaw_deg: 0.0}, size_m: [3.0, 0.6]}
  - {pose: {xy_m: [-6.0, -5.8], yaw_deg: 0.0}, size_m: [3.0, 0.6]}
corral:
  pose: {xy_m: [6.5, -4.0], yaw_deg: 0.0}
  depth_m: 3.0
  width_m: 2.2
  rail_height_m: 0.9
trolleys:
  - {pose: {xy_m: [-2.5,  0.8], yaw_deg: 160.0}, state: idle,     variant: steel_blue}
  - {pose: {xy_m: [ 1.5,  4.2], yaw_deg: 75.0},  state: occupied, variant: steel_yellow}
  - {pose: {xy_m: [ 0.5, -4.5], yaw_deg: -20.0}, state: idle,     variant: black_red}
people:
  - {waypoints_m: [[-5.5, 3.5]], speed_m_s: 0.0, height_m: 1.75, shirt_rgba: [0.20, 0.30, 0.60, 1]}
  - {waypoints_m: [[-1.0, 2.0], [5.0, 2.0]], speed_m_s: 0.9, height_m: 1.68, shirt_rgba: [0.70, 0.20, 0.20, 1]}
  - {waypoints_m: [[6.0, 5.0], [6.0, 0.5], [8.5, 0.5]], speed_m_s: 0.7, height_m: 1.82, shirt_rgba: [0.25, 0.55, 0.30, 1]}
robot_start: {xy_m: [-7.5, 0.0], yaw_deg: 0.0}
demo_route_m: [[-5.0, 0.0], [-4.5, -1.5], [-1.0, -1.5], [0.0, 0.0]]
