# @package _global_
# hold_pixels_fast with a wider head: the paper's CNN (8 channels, 8x8 stride 2, pool 4) and then
# 256 x 256 instead of 64 x 64 before the action (docs/reproduction.md, "A pixel policy
# in minutes"). Why: the fast route's students underfit their teachers (seed 1's action error
# stayed at 0.009 V_max^2, 3x seed 0's, and its hold at 17 of 36); at 256 x 256 seed 1 reaches
# 0.004 and holds 32, seed 0 0.0018 and 34 with a 9.9 deg swing, in ~890 s beside other runs.
# Five seeds: held 34, 32, 36, 36, 36 (mean 34.8; 64 x 64: 31.6), swing 8.6-11.9 deg (mean 10.3;
# 64 x 64: 15.6), ~870 s each: the swing and hold-mean targets still missed.
#   fishrl-train experiment=ablations/hold_pixels_fast_wide seed=0
# (the shipped seeds ran as experiment=ablations/hold_pixels_fast agent.actor.hidden=[256,256] torch_threads=1,
# the same config: docs/runs/pixels_fast/hold_pixels_fast_wide_seed*)
defaults:
  - /experiment/ablations/hold_pixels_fast
name: hold_pixels_fast_wide
agent:
  actor:
    hidden: [256, 256]
