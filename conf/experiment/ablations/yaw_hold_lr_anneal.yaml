# @package _global_
# Ablation of yaw_hold (docs/reproduction.md, "A policy that holds"): both learning rates fall
# linearly to a tenth over the 450k frames the exploration noise anneals over, so the policy
# stops wandering between validations as its data settle near a held heading.
#   fishrl-train experiment=ablations/yaw_hold_lr_anneal
defaults:
  - /experiment/ablations/yaw_hold
name: yaw_hold_lr_anneal
agent:
  lr_end: 0.1
  lr_annealing_frames: 450000
