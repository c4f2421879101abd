# @package _global_
# fast_yaw without the paper's early termination: the episode runs its 60 s and the reward does
# the holding (reaching vs holding, see docs/reproduction.md).
#   fishrl-train experiment=ablations/fast_yaw_hold
defaults:
  - /experiment/fast_yaw
name: fast_yaw_hold
task:
  terminate_on_target: false
