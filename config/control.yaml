# Control (control/): the MPC that tracks paths and docks, and the stand-alone path follower.
# The MPC's bounds must lie within robot.yaml's drive limits (checked at load); each leg's
# reference profile in executive.yaml must lie within the MPC's bounds (checked at load).

mpc:
  horizon: 20                   # steps; fatrop solves N=20 warm-started in about 1.4 ms
  dt_s: 0.1                     # step, s: a 2 s look-ahead
  v_max_m_s: 0.6                # below the drive's 0.8 m/s: headroom to correct while tracking a 0.5 m/s reference
  v_min_m_s: -0.3               # reversing is allowed, slower
  omega_max_rad_s: 1.2          # below the drive's 1.5 rad/s, as above
  a_max_m_s2: 0.5
  alpha_max_rad_s2: 2.0
  # pose error in the reference's frame (longitudinal, lateral, yaw) and effort, per squared unit
  w_long: 200.0
  w_lat: 200.0
  w_yaw: 20.0
  w_v: 5.0                      # match the reference speed
  w_a: 0.1
  w_alpha: 0.05
  terminal_factor: 10.0         # terminal pose weight = factor x stage weight
  # docking: a unicycle fixes a lateral error only by driving, so lateral and yaw weigh more
  dock_w_lat: 300.0
  dock_w_yaw: 60.0
  dock_w_long: 60.0
  dock_speed_m_s: 0.2           # approach speed along the docking curve
  dock_decel_m_s2: 0.15         # how the reference slows to rest at the dock
  solver: fatrop                # structure-exploiting; ipopt when it fails
  fallback: ipopt

# the path_follower node's reference profile for a path it is given (the executive's legs have their own)
follow_limits: {v_max_m_s: 0.5, a_max_m_s2: 0.4, j_max_m_s3: 2.0, omega_max_rad_s: 0.9, alpha_max_rad_s2: 1.5, jerk_angular_rad_s3: 6.0, v_reverse_max_m_s: 0.25}
