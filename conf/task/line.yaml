# Line following (Section 6.2, Fig 10B, Eq 23): theta* = atan2(-g1, g2) - 2 deg * clip(CTE, -10, 10).
defaults:
  - /schema/task@_here_: line   # fishrl/configs.py
  - _self_
name: line
g: [0.0, 1.0, 0.0]            # g1 x + g2 y + g3 = 0 (the x axis)
gain_deg_per_cm: 2.0
cte_clip: 10.0                # cm
correction_sign: -1.0         # as printed; it converges (tests/test_tasks.py)
init_poses: [[0.0, 10.0, 0.0], [0.0, -10.0, 0.0], [0.0, 5.0, -90.0], [0.0, -5.0, 135.0]]
threshold_deg: 10.0
terminate_on_target: false
terminate_on_speed: false
targets: {omega: 0.0, alpha: 0.0, speed: 2.0}
