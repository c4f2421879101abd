# @package _global_
# Ablation of yaw_hold (docs/reproduction.md, "A policy that holds"): the heading term pays for
# abs(theta_e) too (reward.heading_abs = 2, the weight Q gives theta_e^2), so the last degrees of
# a hold are worth as much per degree as the first: at 3 deg the added term is ~19x the quadratic
# one, at 180 deg a third of it. Beyond the paper's Eq 22.
#   fishrl-train experiment=ablations/yaw_hold_l1
defaults:
  - /experiment/ablations/yaw_hold
name: yaw_hold_l1
reward:
  heading_abs: 2.0
