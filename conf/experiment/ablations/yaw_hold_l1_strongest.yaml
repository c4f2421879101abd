# @package _global_
# Ablation of yaw_hold_l1 (docs/reproduction.md, "A policy that holds"): eight times its
# abs(theta_e) weight (reward.heading_abs = 16), the dose-response's step after
# yaw_hold_l1_stronger (8); at 180 deg the added term is 2.5x the quadratic one. Beyond Eq 22.
#   fishrl-train experiment=ablations/yaw_hold_l1_strongest
defaults:
  - /experiment/ablations/yaw_hold_l1
name: yaw_hold_l1_strongest
reward:
  heading_abs: 16.0
