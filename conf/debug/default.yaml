# @package _global_
# Tiny settings on top of any experiment:  fishrl-train experiment=fast_yaw debug=default
env:
  num_envs: 2
collector:
  frames_per_batch: 8
  total_frames: 64
  init_random_frames: 16
buffer:
  size: 500
agent:
  batch_size: 8
logger:
  interval_frames: 16
checkpoint:
  interval_frames: 32
progress_bar: false
