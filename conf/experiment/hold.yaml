# @package _global_
# The recommended hold preset (docs/reproduction.md, "A policy that holds"; shipped as
# docs/runs/yaw_hold_l1_stronger_seed*, the name it was trained under): ablations/yaw_hold with an
# abs(theta_e) reward term of weight 8 (reward.heading_abs = 8, four times yaw_hold_l1's; at 180 deg
# the added term is 1.3x the quadratic one), so the last degrees of a hold are worth resolving.
# Keeps the validation that holds best (validation.score = hold). Beyond Eq 22.
# Over 5 seeds: 36/36 settled, abs(mean SSE) <= 5 deg at 36/36, swing 8.8 deg, 35.6/36 held.
#   fishrl-train experiment=hold
defaults:
  - /experiment/ablations/yaw_hold_l1
name: hold
reward:
  heading_abs: 8.0
validation:
  score: hold
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 30
  mem_gb: 4
