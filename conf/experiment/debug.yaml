# @package _global_
# Runs end to end in seconds (tests, CI):  fishrl-train experiment=debug
# Feeds no figure; it exercises the pixel CNN, the collector, the buffer, checkpoints and logging.
defaults:
  - override /obs: pixels
name: debug   # the run folder (outputs/train/debug/<time>) and the trackers' experiment
env:
  num_envs: 2
  t_total: 10.0
collector:
  frames_per_batch: 8
  total_frames: 96
  init_random_frames: 16
buffer:
  size: 1000
agent:
  batch_size: 16
  actor:
    hidden: [32, 32]
  critic:
    hidden: [32, 32]
logger:
  interval_frames: 16
checkpoint:
  interval_frames: 32
progress_bar: false
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 10
  mem_gb: 2
