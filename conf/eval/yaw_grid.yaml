# Figs 8-9: from theta = 0 to every target in (-180, 180] deg at 10 deg steps, 60 s each, one batch.
defaults:
  - /schema/eval@_here_: yaw_grid   # fishrl/configs.py
  - _self_
suite: yaw_grid
duration_s: 60.0
step_deg: 10.0
threshold_deg: 10.0
hold_window_s: 30.0   # last_abs_max_deg: the largest abs(theta_e) in the last 30 s (the paper's "within +-5 deg")
