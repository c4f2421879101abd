# Eq 22 without the angle-of-attack term (Q_alpha = 0), otherwise the paper's weights. An ablation,
# not the paper: Q_alpha = 2000 makes alpha^2 ~99 % of the paper reward, and the heading is left
# to ~1 %. With it removed, fast_yaw_hold learns to hold (docs/reproduction.md, Results):
#   fishrl-train experiment=ablations/fast_yaw_hold reward=no_alpha
eta: 1.212e-7
Q: [2.0, 0.05, 0.0, 0.01]     # theta, omega, alpha, v_total
R: [0.001, 0.0, 0.001, 0.0]   # V1, V2, V3, V4
effort_on: voltages
