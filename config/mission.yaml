timing:
  physics_rate_hz: 240.0
  control_rate_hz: 20.0
default_scene: default
