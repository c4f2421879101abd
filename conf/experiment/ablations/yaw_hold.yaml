# @package _global_
# The hold preset: reach the target and hold it (beyond the paper's Fig 9). The ablations start
# from it; the recommended preset is experiment=hold (this + an abs(theta_e) reward term).
#   fishrl-train experiment=ablations/yaw_hold            (~15 min on a 2-core CPU, obs=state)
# fast_yaw_hold (no early termination, 60 s episodes) with, found by the sweep in
# docs/reproduction.md ("A policy that holds"):
#   reward=hold          Eq 22 on the heading alone: Q_alpha = Q_v = 0 (the alpha term is ~99 % of
#                        the paper's reward; the speed term pays for flapping)
#   500k frames          the validation error still falls at 300k
#   OU noise annealed    sigma 4 V -> 0.4 V over 450k frames: late data near a held heading
defaults:
  - /experiment/ablations/fast_yaw_hold
  - override /reward: hold
name: yaw_hold
collector:
  total_frames: 500000
buffer:
  size: 500000
agent:
  exploration:
    eps_end: 0.1
    annealing_frames: 450000
