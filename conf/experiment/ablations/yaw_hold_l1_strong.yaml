# @package _global_
# Ablation of yaw_hold_l1 (docs/reproduction.md, "A policy that holds"): twice its abs(theta_e)
# weight (reward.heading_abs = 4), since the linear term is what cut the hold's swing; at 3 deg the
# added term is ~38x the quadratic one, at 180 deg two thirds of it. Beyond the paper's Eq 22.
#   fishrl-train experiment=ablations/yaw_hold_l1_strong
defaults:
  - /experiment/ablations/yaw_hold_l1
name: yaw_hold_l1_strong
reward:
  heading_abs: 4.0
