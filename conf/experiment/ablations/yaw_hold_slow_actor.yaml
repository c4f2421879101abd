# @package _global_
# Ablation of yaw_hold (docs/reproduction.md, "A policy that holds"): half the actor's learning
# rate (5e-5), so the policy moves less from one validation to the next (yaw_hold's seed 0 holds
# 24 of 36 validation targets at 321k frames and 11 deg average error 10k frames later).
#   fishrl-train experiment=ablations/yaw_hold_slow_actor
defaults:
  - /experiment/ablations/yaw_hold
name: yaw_hold_slow_actor
agent:
  lr_actor: 5.0e-5
