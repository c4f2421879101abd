# Fig 10B: the yaw policy following the line g1 x + g2 y + g3 = 0 from several initial poses.
defaults:
  - /schema/eval@_here_: line   # fishrl/configs.py
  - _self_
suite: line
duration_s: 300.0
task:
  g: [0.0, 1.0, 0.0]
  init_poses: [[0.0, 10.0, 0.0], [0.0, -10.0, 0.0], [0.0, 5.0, -90.0], [0.0, -5.0, 135.0], [0.0, 8.0, 90.0]]
