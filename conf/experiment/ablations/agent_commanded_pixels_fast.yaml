# @package _global_
# The commanded-speed agent from the image, by hold_pixels_fast's route: the CNN
# actor on the 128x128 image + vector, taught by DAgger on the actions of the shipped state policy
# of the same seed (ablations/agent_commanded), with its tasks, rewards and agent validation.
#   fishrl-train experiment=ablations/agent_commanded_pixels_fast seed=0
# The distillation settings are hold_pixels_fast's (docs/reproduction.md, "A pixel policy in minutes").
defaults:
  - /experiment/ablations/agent_commanded
  - override /obs: pixels
name: agent_commanded_pixels_fast
torch_threads: 2
env:
  num_envs: 64
collector:
  frames_per_batch: 64
distill:
  teacher: docs/runs/agent/agent_commanded_seed${seed}/checkpoints/policy_best.pt
  iterations: 10
  updates_per_iteration: 1000
  batch_size: 128
  lr_end: 0.1
  hold_weight: 4.0
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 60
  mem_gb: 8
