# How kind the twin is (sim/twin/realism.py). `ideal`: depth noise independent per pixel and the
# camera exactly where the robot believes it is (control-only work). `d435i`: what an active
# stereo camera on a real robot gives.
ideal:
  depth: independent            # camera.yaml's depth model: Gaussian per pixel, edge and random dropouts
  stereo: {baseline_m: 0.050, subpixel_px: 0.08, correlation_px: 8.0, correlated_fraction: 0.7, flying_pixel_prob: 0.5, shadows: true}  # unused by `independent`
  colour: {noise_dn: 0.0, exposure_s: 0.0, gain_range: [1.0, 1.0], white_balance: 0.0}
  mount_error: {position_m: 0.0, angle_deg: 0.0}
  floor_friction: [1.0, 1.0]
  perception_latency_s: 0.0
  command_latency_steps: 0
d435i:
  depth: stereo
  # D435/D435i: 50 mm baseline; Intel's depth-quality tests put the subpixel RMS near 0.08 px,
  # so at fx 615 px the depth error is z^2 * 0.08 / (615 * 0.05) = 2.6 mm at 1 m, 94 mm at 6 m.
  # The matcher correlates over windows: most of the error is shared by neighbours 8 px apart.
  stereo: {baseline_m: 0.050, subpixel_px: 0.08, correlation_px: 8.0, correlated_fraction: 0.7, flying_pixel_prob: 0.5, shadows: true}
  # colour: sensor noise of a few 8-bit steps, a 10 ms indoor exposure (a 0.6 rad/s scan smears
  # 3.7 px at fx 615), auto-exposure and white balance off by up to 15 % and 5 % per run
  colour: {noise_dn: 2.5, exposure_s: 0.010, gain_range: [0.85, 1.15], white_balance: 0.05}
  mount_error: {position_m: 0.01, angle_deg: 0.5}   # per run, unknown to the robot
  # sealed concrete to polished terrazzo and dusty tiles: the drive wheels' rubber grips less
  # (the hall's 1.0 times the wheel's own coefficient), so hard starts and turns slip
  floor_friction: [0.5, 1.0]
  # the whole-frame pipeline takes 27 ms median on 2 loaded cores (bench perceive), the rear-plane
  # fit and depth obstacles more, DDS a few ms: a percept arrives up to a frame (0.1 s at 10 Hz) late
  perception_latency_s: 0.1
  command_latency_steps: 1      # the motor controller applies a command one control period later
