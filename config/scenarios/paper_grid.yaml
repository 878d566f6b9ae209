# Docking from the paper's real-experiment grid: a trolley at 0-90 deg from the camera every
# 15 deg, 3-9 m every 1.5 m, rotated every 30 deg: all 420 placements, in view of the first image
# or not (the robot turns a full circle to find the trolley). The robot scans, plans to the
# trolley's rear, refines on the rear panel, docks and grasps; the run ends when the grasp holds.
name: paper_grid
description: >
  Docking from the paper's real-experiment grid (directions 0-90 deg every 15 deg from the
  camera, distances 3-9 m every 1.5 m, trolley yaw every 30 deg), all 420 placements whether or
  not the trolley is in view at the start; an empty 30 x 24 m hall.
scene:
  hall: {size_m: [30.0, 24.0], wall_height_m: 4.0, wall_thickness_m: 0.3, floor_rgba: [0.78, 0.76, 0.72, 1], wall_rgba: [0.88, 0.89, 0.91, 1], floor_tile_m: 0.6}
  corral: {pose: {xy_m: [12.0, 9.0], yaw_deg: 0.0}, depth_m: 2.0, width_m: 2.0, rail_height_m: 0.9}
max_sim_s: 150.0
grid:
  robot_start: {xy_m: [-12.0, -9.0], yaw_deg: 0.0}
  directions_deg: [0, 15, 30, 45, 60, 75, 90]
  distances_m: [3.0, 4.5, 6.0, 7.5, 9.0]
  trolley_yaws_deg: [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]
  in_view_only: false
  state: idle
  variants: [steel_blue, steel_yellow, black_red]
bars: {success_rate: 0.98, lateral_m_p95: 0.02, longitudinal_m_p95: 0.02, yaw_deg_p95: 1.0}
ci: [dir015_d06.0_yaw210]  # a near frontal dock is tests/e2e/test_mission.py
