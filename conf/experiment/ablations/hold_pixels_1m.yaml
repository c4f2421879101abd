# @package _global_
# hold_pixels trained twice as long: 1M frames (248k updates at one per four) instead of 500k.
# Why: no validated actor of two straight 500k seeds held more than 21 of 36 on
# the test grid (docs/reproduction.md, "Straight runs, kept by the 72-target validation"), so the
# 500k runs stop before DDPG from pixels has converged to a hold. Validated on 72 targets
# (-177.5..177.5 deg at 5 deg), ranked by hold + swing, every validated actor kept (rounds.csv:
# sweeps/score_rounds.py); the buffer is checkpointed every 50k frames, so a run of two sittings
# (~4.5 h of a core) resumes with it: the same command again.
#   fishrl-train experiment=ablations/hold_pixels_1m seed=0 torch_threads=1
# The first 500k frames are the command of docs/runs/pixels_ddpg/hold_pixels_val72_seed* (the same
# keys, given there on the command line; tests/test_presets.py holds them equal).
# Result: seeds 0-2 each settle 36/36 and hold 36/36 within 5 deg on the test grid (swing 7.3,
# 8.3 and 5.6 deg; seed 2 ran on two threads, ~2.3 h), so the mean meets every hold target
# (docs/reproduction.md, "Twice the frames").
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
