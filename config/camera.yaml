# RGB-D camera, D435i-like colour stream with depth aligned to it.
width_px: 640
height_px: 480
fx_px: 615.0
fy_px: 615.0
cx_px: 320.0
cy_px: 240.0
near_m: 0.05
far_m: 40.0
rate_hz: 10.0
renderer: auto      # auto: EGL where its plugin loads, else TinyRenderer
depth:
  min_range_m: 0.3
  max_range_m: 10.0
  sigma_base_m: 0.001
  sigma_quadratic_per_m: 0.0026   # ~2.6 mm at 1 m, ~6.5 cm at 5 m
  edge_threshold_m: 0.10
  edge_dropout_prob: 0.6
  random_dropout_prob: 0.002
