# Eq 22 on the heading alone (an ablation, not the paper): Q_alpha = 0 as in reward=no_alpha, and
# Q_v = 0, so nothing pays the fish to keep swimming (the paper's v* = 2 cm/s is never reached here
# and its term rewards flapping). theta and omega keep the paper's weights, R its effort penalty.
#   fishrl-train experiment=ablations/yaw_hold      (docs/reproduction.md, "A policy that holds")
eta: 1.212e-7
Q: [2.0, 0.05, 0.0, 0.0]      # theta, omega, alpha, v_total
R: [0.001, 0.0, 0.001, 0.0]   # V1, V2, V3, V4
effort_on: voltages
