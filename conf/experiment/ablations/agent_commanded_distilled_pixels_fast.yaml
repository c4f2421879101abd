# @package _global_
# ablations/agent_commanded_distilled from the image: the paper's CNN actor on the
# 128x128 image + vector, taught by DAgger as the state student is, by the same two teachers of its
# seed (the hold preset's policy in hold episodes, agent_commanded's in go episodes), with
# hold_pixels_fast's distillation settings (docs/reproduction.md, "A pixel policy in minutes").
#   fishrl-train experiment=ablations/agent_commanded_distilled_pixels_fast seed=0
defaults:
  - /experiment/ablations/agent_commanded_pixels_fast
name: agent_commanded_distilled_pixels_fast
distill:
  hold_teacher: docs/runs/yaw_hold_l1_stronger_seed${seed}/checkpoints/policy_best.pt
validation:
  line_tolerance_cm: 2.0   # as the state student's: a converged line scores 1, the hold decides
