# Beyond the paper: the yaw grid (60 s, 10 deg steps) on fish scaled from the fish group's values,
# all cases in one batch; writes robustness.csv (per target), robustness_summary.csv and robustness.png.
#   fishrl-eval policy=<run> eval=robustness
defaults:
  - /schema/eval@_here_: robustness   # fishrl/configs.py
  - _self_
suite: robustness
duration_s: 60.0
step_deg: 10.0
threshold_deg: 10.0
hold_window_s: 30.0
factors: [0.5, 0.71, 1.0, 1.41, 2.0]
groups:                 # parameters scaled together (an override replaces the list)
  - [J_z, K_M]          # yaw inertia and damping
  - [C_th]              # the muscle's thermal time constant tau = C_th / lambda
  - [K_j1, K_j2]        # thrust coefficients of both joints
