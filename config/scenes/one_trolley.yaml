# The default hall with one trolley near the corral and no people: a short mission (about 2 min
# of sim time) for a first try, the ROS 2 graph test and demos.
name: one_trolley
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
  - {pose: {xy_m: [4.0, -1.5], yaw_deg: 0.0}, state: idle, variant: steel_blue}
people: []
robot_start: {xy_m: [1.0, -1.0], yaw_deg: 0.0}
