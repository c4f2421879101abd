# @package _global_
# A holding pixel policy in minutes: the paper's CNN actor on the 128x128 image + vector, trained by
# DAgger on the actions of the shipped state policy of the same seed (yaw_hold_l1_stronger, ~13 min
# of its own training, counted apart in the card's `teacher`) instead of by DDPG from pixels (~2 h).
#   fishrl-train experiment=ablations/hold_pixels_fast seed=0      (seeds 0-4: the shipped teachers)
#   fishrl-train experiment=ablations/hold_pixels_fast distill.teacher=<an obs=state policy_best.pt>
# Five seeds (docs/runs/pixels_fast/hold_pixels_fast_seed*, 18-23 min each here): 36/36 settled,
# 180 deg in 3.0-3.5 s, held within 5 deg over the last 30 s at 34, 17, 35, 36, 36 of 36, but a
# median swing after settling of 10.5-22.2 deg (hold_pixels' DDPG seed: 8.3; docs/reproduction.md,
# "A pixel policy in minutes").
# What differs from hold_pixels and why (docs/reproduction.md, "A pixel policy in minutes"):
#   distill.teacher   labels every visited step with the teacher's action (fishrl/distill.py)
#   env.num_envs 64   a round is 64 fish x 128 steps (~one 60 s episode each): the batched env's
#                     rendering is ~9,000 frames/s at 64 fish, so the supervised steps dominate
#   10 rounds x 1000 Adam steps of 128 frames: beta 1, 0.5, 0.25, ... (the student drives from round 2)
#   torch_threads 2   one process; both cores speed up the convolution
defaults:
  - /experiment/hold
  - override /obs: pixels
name: hold_pixels_fast
torch_threads: 2
env:
  num_envs: 64
collector:
  frames_per_batch: 64     # unused by distillation; a multiple of env.num_envs as every run's
distill:
  teacher: docs/runs/yaw_hold_l1_stronger_seed${seed}/checkpoints/policy_best.pt
  iterations: 10
  updates_per_iteration: 1000
  batch_size: 128         # ~half the time of 256 a step: 10,000 steps fit the 30-minute budget
  lr_end: 0.1             # Adam's rate falls to 1e-4: seed 0 at a constant 1e-3 held 34, 23, 30, 34 of the
                          # 36 validation targets in its last four rounds
  hold_weight: 4.0        # steps within 10 deg of the target count 4x: seed 0 held 34 of 36 on the test grid
                          # (27 without), seed 1 17 (16); docs/reproduction.md, "A pixel policy in minutes"
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 60
  mem_gb: 8
