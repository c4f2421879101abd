# @package _global_
# hold_pixels trained twice as long: 1M frames (248k updates at one per four) instead of 500k
# (issue 29 item 1; docs/reproduction.md, "Twice the frames"). Why: no validated actor of two
# straight 500k seeds held more than 21 of 36 on the test grid, so the 500k runs stop before DDPG
# from pixels has converged to a hold. Validated on 72 targets (-177.5..177.5 deg at 5 deg), ranked
# by hold + swing, every validated actor kept (rounds.csv); the buffer is checkpointed every 50k
# frames, so a run of two sittings (~4.5 h of a core) resumes with it.
#   fishrl-train experiment=ablations/hold_pixels_1m seed=0 torch_threads=1
# (the shipped seeds ran as experiment=hold_pixels with these keys on the command line, the first
# 500k frames as docs/runs/pixels_ddpg/hold_pixels_val72_seed*, then resumed with
# collector.total_frames=1000000: the same config)
defaults:
  - /experiment/hold_pixels
name: hold_pixels_1m
collector:
  total_frames: 1000000
validation:
  step_deg: 5.0
  offset_deg: 2.5
  score: hold_swing
  keep_each: true
buffer:
  checkpoint: true
checkpoint:
  interval_frames: 50000
