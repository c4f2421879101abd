# Waypoint following (Section 6.2, Fig 10A): a square about the origin, 32 cm sides (> 2 BL).
defaults:
  - /schema/task@_here_: waypoints   # fishrl/configs.py
  - _self_
name: waypoints
waypoints: [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]   # cm, in order
radius: 1.0                   # reached within 1 cm
cyclic: true
init_pose: [0.0, 0.0, 0.0]    # x (cm), y (cm), theta (deg)
threshold_deg: 10.0
terminate_on_target: false
terminate_on_speed: false
targets: {omega: 0.0, alpha: 0.0, speed: 2.0}
