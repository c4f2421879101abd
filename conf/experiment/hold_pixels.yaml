# @package _global_
# The recommended hold preset (hold) with the paper's observation: the 128x128
# body-curvature image + vector, read by the CNN actor.
#   fishrl-train experiment=hold_pixels     (~2 h on a 2-core CPU)
# Seeds 0-2 (docs/runs/yaw_hold_pixels, _seed1, _seed2; its name until 2026-12-17): 36/36 settled and
# abs(mean SSE) <= 5 deg at 36/36 in each, swing 8.3, 10.2, 9.4 deg, held within 5 deg over the last
# 30 s at 33, 21, 35 of 36 (the state preset's five seeds: 34-36; docs/reproduction.md, "Over three seeds").
# What differs from hold and why (as fast_yaw_pixels differs from fast_yaw):
#   obs=pixels          the paper's observation
#   utd_ratio 0.25      one update per 4 env steps: the pixel update is ~20x dearer than the state one
#   torch_threads 2     one process; both cores speed up the convolution
#   buffer 400k         chosen when it meant ~13 GB of images; with the frame-once buffer since (16.8 KB a
#                       frame, docs/performance.md) it is ~6.7 GB, and 500k would fit (8.4 GB); kept for the shipped seeds
defaults:
  - /experiment/hold
  - override /obs: pixels
name: hold_pixels
torch_threads: 2
buffer:
  size: 400000
agent:
  utd_ratio: 0.25
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 180
  mem_gb: 20
