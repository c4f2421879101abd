# @package _global_
# Ablation of yaw_hold_l1 (docs/reproduction.md, "A policy that holds"): four times its
# abs(theta_e) weight (reward.heading_abs = 8), the next step of the dose-response after
# yaw_hold_l1_strong (4); at 180 deg the added term is 1.3x the quadratic one. Beyond Eq 22.
#   fishrl-train experiment=yaw_hold_l1_stronger
defaults:
  - yaw_hold_l1
name: yaw_hold_l1_stronger
reward:
  heading_abs: 8.0
