# Domain randomization (fishrl/envs/randomization.py): every reset draws each fish's parameters
# log-uniformly within these factors of the fish group's values; the factors drawn are logged as
# fish/<name> in metrics.csv. Covers what the robustness suite varies (eval=robustness).
#   fishrl-train experiment=ablations/yaw_hold env=randomized
defaults:
  - default
  - _self_
randomize:
  J_z: [0.5, 2.0]        # yaw inertia
  K_M: [0.5, 2.0]        # yaw damping
  K_D: [0.5, 2.0]        # body drag
  K_j1: [0.5, 2.0]       # thrust coefficients
  K_j2: [0.5, 2.0]
  K_M1: [0.5, 2.0]       # yaw-moment arms of the thrusts
  K_M2: [0.5, 2.0]
  k_m: [0.7, 1.4]        # muscle stiffness
  c_m: [0.7, 1.4]        # thermal force constant
  C_th: [0.5, 2.0]       # thermal mass: the muscle's time constant tau = C_th / lambda
  lam: [0.7, 1.4]        # thermal conductivity
