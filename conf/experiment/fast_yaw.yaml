# @package _global_
# The paper's yaw task and reward, chosen to learn on a 2-core CPU within 30 minutes.
#   fishrl-train experiment=fast_yaw            (~11 min; then: fishrl-eval policy=<run>/checkpoints/policy_best.pt eval=yaw_grid)
# Feeds Figs 8-9 (and Fig 7, 10 through fishrl-eval). What differs from experiment=paper and why:
#   obs=state         the image replaced by the joint angles and rates it encodes (no CNN)
#   16 batched fish   more episodes (and start headings) per wall second
#   60 s episodes     the evaluation horizon; early termination at |theta_e| <= 10 deg as in the paper
#   64x64 networks    updates are the bottleneck on this CPU (300x400: ~60 updates/s)
#   reward_scale 1e5  rewards of ~1e-6 per step scaled inside the loss only; the optimum is unchanged
#   OU variance 16    sigma = 4 V (Table 1: 0.8, i.e. 0.9 V, is ~2 % of the +-25 V range)
#   validation        every 10k frames on targets between the test grid's; the best -> policy_best.pt
defaults:
  - override /obs: state
name: fast_yaw
env:
  num_envs: 16
  t_total: 60.0
collector:
  frames_per_batch: 32
  total_frames: 300000
  init_random_frames: 5000
buffer:
  size: 300000
  checkpoint: false
agent:
  actor:
    hidden: [64, 64]
  critic:
    hidden: [64, 64]
  exploration:
    variance: 16.0
  tau: 0.005
  reward_scale: 1.0e5
  compile: true
logger:
  interval_frames: 5000
checkpoint:
  interval_frames: 20000
validation:
  interval_frames: 10000   # ~0.5 s each; the best policy so far -> checkpoints/policy_best.pt
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 30
  mem_gb: 4
