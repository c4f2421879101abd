# @package _global_
# The hold preset in 100k frames, by RL alone (no teacher, no weights from another run): about a
# minute of training on a 2-core CPU, one thread (docs/reproduction.md, "A policy in two minutes").
#   fishrl-train experiment=hold_fast seed=0
# What differs from experiment=hold (500k frames) and why, each measured on two seeds or more:
#   100k frames            the budget; exploration noise annealed by 70k (hold: by 450k), so the
#                          last 30k frames refine the hold with the end noise
#   lr 1e-3 / 2e-3         actor / critic (hold: 1e-4 / 1e-3): near the hold in half the frames
#   hold bonus 6 within 3  reward.hold_bonus: +6 eta a step while abs(theta_e) < 3 deg, beside
#                          heading_abs's abs(theta_e): pays for the hold band itself, where the
#                          penalty terms pay almost nothing (without it: 1 seed of 5)
#   agent.n_steps 3        3-step returns (TorchRL's MultiStep): the heading's reward reaches the
#                          critic's target three steps sooner
#   frames_per_batch 128   8 steps of each of the 16 fish a batch, so a 3-step window fits in it
#   validation every 2.5k  ranked by the hold and the swing (validation.score=hold_swing): ~0.1 s
#                          each, and the kept policy is the best of 40
# Meets every hold target on the test grid in 5 of 5 seeds, ~75 s each (docs/reproduction.md).
defaults:
  - /experiment/hold
name: hold_fast
collector:
  total_frames: 99968       # 781 batches of 128: the collector ends on a whole batch, so 100k would be 100,096
  frames_per_batch: 128
buffer:
  size: 100000
reward:
  hold_bonus: 6.0
  hold_deg: 3.0
agent:
  lr_actor: 1.0e-3
  lr_critic: 2.0e-3
  n_steps: 3
  exploration:
    annealing_frames: 70000
validation:
  interval_frames: 2500
  score: hold_swing
checkpoint:
  interval_frames: 50000
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 10
  mem_gb: 4
