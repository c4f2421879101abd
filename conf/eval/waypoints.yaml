# Fig 10A: the yaw policy steering at four waypoints on a square (32 cm sides), visited cyclically.
suite: waypoints
duration_s: 600.0
task:
  waypoints: [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]
  radius: 1.0
