# Odometry: wheel travel with the gyro's heading (planning/odometry/fusion.py). The gyro's zero-rate
# offset is taken while the wheels stand still; a 1 % wheel radius error no longer bends the path.
use_gyro: true
still_speed_m_s: 0.002    # wheel speed below this (and travel in the period): standing
still_rate_rad_s: 0.004   # wheel turn rate below this
still_min_s: 0.5          # standing this long before the offset is taken
offset_window_s: 5.0      # the offset is the mean rate over the last this much standing
