# @package _global_
# The paper's observation (128x128 body-curvature image + vector) and CNN actor, trained on a
# 2-core CPU within 30 minutes:  fishrl-train experiment=fast_yaw_pixels
# fast_yaw's batching, episodes, reward and exploration, with pixels. What differs and why:
#   obs=pixels          the paper's observation: the actor's 8x8 stride-2 CNN reads the image
#   utd_ratio 0.25      one update per 4 env steps: the pixel update is ~20x dearer than the state one
#   torch_threads 2     one process; both cores speed up the convolution
#   128k frames         the validation grid reached 36/36 near 100k frames in a trial
#   buffer 128k         every transition kept (~4.2 GB of uint8 images in RAM)
defaults:
  - /experiment/fast_yaw
  - override /obs: pixels
name: fast_yaw_pixels
torch_threads: 2
collector:
  total_frames: 128000
buffer:
  size: 128000
agent:
  utd_ratio: 0.25
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 60
  mem_gb: 8
