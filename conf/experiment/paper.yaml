# @package _global_
# Table 1 as printed: 300 s episodes, early termination, 5000 episodes (<= 3,000,000 frames),
# pixels, CNN actor, 300x400 networks, 1,000,000-transition buffer on disk (~33 GB).
#   fishrl-train experiment=paper
# Feeds Figs 7-10 as the paper made them. Expected wall time: see docs/performance.md.
defaults:
  - override /obs: pixels
  - override /buffer: memmap
name: paper
env:
  num_envs: 1
  t_total: 300.0
collector:
  frames_per_batch: 1
  total_frames: 3000000       # a cap: 5000 episodes of at most 600 steps
  total_episodes: 5000
  init_random_frames: 128
torch_threads: 2              # one process: both cores speed up the 8x8 convolution
agent:
  compile: true               # the update as one compiled graph: ~20 % more updates/s here (~1 min to compile)
logger:
  interval_frames: 2000
checkpoint:
  interval_frames: 20000
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 240
  mem_gb: 8
