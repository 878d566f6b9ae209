# Airport luggage trolley, 0.79 x 0.52 x 1.01 m. Trolley frame: origin at the centre of the
# footprint on the floor, x toward the front (basket nose), y left, z up; rear at x = -0.395.
length_m: 0.79
width_m: 0.52
height_m: 1.01
mass_kg: 16.0
tube_radius_m: 0.015
rear_frame_x_m: -0.375
handle_height_m: 0.995
handle_half_width_m: 0.245
deck_height_m: 0.20
panel_x_m: -0.36
panel_z_range_m: [0.34, 0.86]
panel_half_width_m: 0.22
panel_thickness_m: 0.008
basket_x_range_m: [-0.35, -0.05]
basket_z_range_m: [0.66, 0.86]
caster_x_m: 0.30
caster_y_m: 0.21
wheel_radius_m: 0.0625
wheel_width_m: 0.03
caster_trail_m: 0.035
caster_friction_nm: 0.05
grasp_feature_m: [-0.375, 0.0, 0.30]
luggage_mass_kg: 15.0
# The 6-keypoint prior p_i = (X_i, Y_i, H_i): handle ends, and the caster swivel axes at hub height.
keypoints:
  - {name: handle_left,       offset_m: [-0.375,  0.245, 0.995]}
  - {name: handle_right,      offset_m: [-0.375, -0.245, 0.995]}
  - {name: rear_wheel_left,   offset_m: [-0.30,   0.21,  0.0625]}
  - {name: rear_wheel_right,  offset_m: [-0.30,  -0.21,  0.0625]}
  - {name: front_wheel_left,  offset_m: [ 0.30,   0.21,  0.0625]}
  - {name: front_wheel_right, offset_m: [ 0.30,  -0.21,  0.0625]}
variants:
  - {name: steel_blue,   frame_rgba: [0.72, 0.74, 0.77, 1], panel_rgba: [0.10, 0.30, 0.65, 1], basket_rgba: [0.60, 0.62, 0.66, 1], specular: 0.8}
  - {name: steel_yellow, frame_rgba: [0.72, 0.74, 0.77, 1], panel_rgba: [0.95, 0.78, 0.10, 1], basket_rgba: [0.60, 0.62, 0.66, 1], specular: 0.8}
  - {name: black_red,    frame_rgba: [0.12, 0.12, 0.13, 1], panel_rgba: [0.80, 0.12, 0.12, 1], basket_rgba: [0.20, 0.20, 0.22, 1], specular: 0.3}
  - {name: grey_white,   frame_rgba: [0.45, 0.46, 0.48, 1], panel_rgba: [0.93, 0.93, 0.92, 1], basket_rgba: [0.40, 0.41, 0.43, 1], specular: 0.5}
  - {name: green_plastic, frame_rgba: [0.15, 0.45, 0.25, 1], panel_rgba: [0.85, 0.88, 0.84, 1], basket_rgba: [0.15, 0.45, 0.25, 1], specular: 0.1}
