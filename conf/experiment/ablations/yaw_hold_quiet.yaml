# @package _global_
# Ablation of yaw_hold (docs/reproduction.md, "A policy that holds"): the exploration noise
# annealed to a fifth of yaw_hold's end, sigma 4 V -> 0.08 V over 450k frames, so the last data
# come from nearly the deterministic policy at a held heading.
#   fishrl-train experiment=ablations/yaw_hold_quiet
defaults:
  - /experiment/ablations/yaw_hold
name: yaw_hold_quiet
agent:
  exploration:
    eps_end: 0.02
