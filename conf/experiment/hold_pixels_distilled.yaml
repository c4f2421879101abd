# @package _global_
# The fast pixel route: the paper's CNN actor on the 128x128 image + vector, taught by
# the shipped state policy of its seed (the hold preset's docs/runs/yaw_hold_l1_stronger_seed<N>,
# ~13 min of its own training, counted apart in the card's `teacher`) by DAgger on its actions,
# instead of by DDPG from the pixels (hold_pixels, ~2 h here).
#   fishrl-train experiment=hold_pixels_distilled seed=0      (seeds 0-4: the shipped teachers)
#   fishrl-train experiment=hold_pixels_distilled distill.teacher=<an obs=state policy_best.pt>
# = ablations/hold_pixels_fast_wide (the paper's CNN, then 256 x 256 before the action) over 20
# DAgger rounds instead of 10: at 10 rounds the students' action error was still falling (seed 1:
# 0.0039 V_max^2 at round 10, 0.0022 at round 20) and three seeds of five swung > 10 deg after settling.
# The round kept is the one the 72-target validation below ranks best by hold and swing.
# Five seeds: docs/runs/hold_pixels_distilled_seed* (docs/reproduction.md, "Which round to keep";
# they ran as experiment=hold_pixels_distilled validation.keep_each=true). The earlier five, kept by
# the default 36-target validation on the hold alone (seed 0 then held 33 of 36), are in
# docs/runs/pixels_fast/hold_pixels_fast_wide_r20_seed*: the same students round by round.
defaults:
  - /experiment/ablations/hold_pixels_fast_wide
name: hold_pixels_distilled
distill:
  iterations: 20
validation:                # 72 targets (none on the test grid's or the old validation's), ranked by
  step_deg: 5.0            # the hold plus the swing: with the 36-target grid and the hold alone, seed 0
  offset_deg: 2.5          # kept its round 20 (test grid: 33 held) over rounds 14-19, which held 36
  score: hold_swing        # (docs/reproduction.md, "Which round to keep")
