# Eq 22 for path following (not the paper's weights): the heading and yaw-rate terms of reward=hold
# and a speed term, Q_v = 0.5 on (v* - v_total)^2 with v* = 2 cm/s, so that the fish keeps swimming
# while it steers (with Q_v = 0 the hold policies drift at ~0.07 cm/s and reach one waypoint in
# 600 s). Q_alpha stays 0 (reward=no_alpha); R is the paper's effort penalty.
#   fishrl-train experiment=path_follow      (docs/reproduction.md, "Path following")
eta: 1.212e-7
Q: [2.0, 0.05, 0.0, 0.5]      # theta, omega, alpha, v_total
R: [0.001, 0.0, 0.001, 0.0]   # V1, V2, V3, V4
effort_on: voltages
