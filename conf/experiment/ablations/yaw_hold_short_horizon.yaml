# @package _global_
# Ablation of yaw_hold (docs/reproduction.md, "A policy that holds"): a discount of 0.95 instead
# of 0.99, a horizon of ~20 action steps (10 s) instead of ~100 (50 s). The turn to any target
# takes ~3 s, so the shorter horizon still sees it; the critic's targets are ~5x smaller and less
# noisy, which is what a precise hold needs.
#   fishrl-train experiment=ablations/yaw_hold_short_horizon
defaults:
  - /experiment/ablations/yaw_hold
name: yaw_hold_short_horizon
agent:
  gamma: 0.95
