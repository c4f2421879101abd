# Fig 7: from (0, 0, -178 deg) to theta* = 0.
defaults:
  - /schema/eval@_here_: yaw_manoeuvre   # fishrl/configs.py
  - _self_
suite: yaw_manoeuvre
duration_s: 60.0
start_deg: -178.0
target_deg: 0.0
threshold_deg: 10.0
