# The collection robot. base_link: centre of the wheel axle, on the floor; x forward, y left, z up.
base:
  length_m: 0.45
  width_m: 0.41
  height_m: 1.20
  mass_kg: 38.0
  clearance_m: 0.05
wheels:
  radius_m: 0.08
  width_m: 0.04
  track_m: 0.34
  mass_kg: 1.0
  max_torque_nm: 25.0
  friction: 1.0
casters:
  radius_m: 0.03
  offset_x_m: 0.17
limits:
  v_max_m_s: 0.8
  omega_max_rad_s: 1.5
  accel_max_m_s2: 0.8
  alpha_max_rad_s2: 2.5
odometry:
  wheel_sigma_m_per_sqrt_m: 0.002
# The camera IMU's yaw rate. BMI055 datasheet: noise 0.014 deg/s/sqrt(Hz), zero-rate offset up to
# +-1 deg/s (the robot estimates it standing still), offset drift ~0.015 deg/s per kelvin, and
# sensitivity +-1 % before the IMU calibration the camera stores (a few tenths of a percent after).
gyro:
  noise_rad_s_per_sqrt_hz: 2.4e-4
  bias_rad_s: 0.0175
  bias_walk_rad_s_per_sqrt_s: 3.0e-5
  scale_error: 0.003
camera_mount:      # RealSense D435i-like, at 0.57 m, level
  x_m: 0.20
  y_m: 0.0
  z_m: 0.57
  pitch_rad: 0.0
manipulator:
  lift_range_m: [0.15, 0.60]
  reach_range_m: [0.0, 0.30]
  gripper_open_m: 0.06
  finger_length_m: 0.03
  lift_speed_m_s: 0.15
  reach_speed_m_s: 0.15
  gripper_speed_m_s: 0.05
  accel_max_m_s2: 0.5
  jerk_max_m_s3: 3.0
  grasp_tolerance_m: 0.015
  jaw_beam_inset_m: 0.003
