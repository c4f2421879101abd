# Fig 10A: the yaw policy steering at four waypoints on a square (32 cm sides), visited cyclically.
defaults:
  - /schema/eval@_here_: waypoints   # fishrl/configs.py
  - _self_
suite: waypoints
duration_s: 600.0
task:
  waypoints: [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]
  radius: 1.0
