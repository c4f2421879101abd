# @package _global_
# The one agent from the image: the paper's CNN actor on the 128x128 image + vector, taught by DAgger
# by the two teachers of its seed, as ablations/agent_commanded_distilled_pixels_fast, with the
# recipe that holds from images in hold_pixels_distilled: the wide head (256 x 256 after the CNN),
# 20 rounds, and the round kept by a 72-target validation grid that ranks the hold and the swing
# (validation.score=hold_swing: the agent score's hold part then reads both), as well as the
# waypoints and the line. Every round's student is kept (validation.keep_each).
#   fishrl-train experiment=agent_pixels seed=0
# Five seeds (docs/runs/agent/agent_pixels_seed*): every one-agent target in seeds 0, 3 and 4; seeds 1
# and 2 swing 10.8 and 12.0 deg after settling (docs/reproduction.md, "One agent").
defaults:
  - /experiment/ablations/agent_commanded_distilled_pixels_fast
name: agent_pixels
agent:
  actor:
    hidden: [256, 256]
distill:
  iterations: 20
  dataset_size: 200000     # room for every round (20 x 8,192 = 164k frames)
validation:
  keep_each: true
  step_deg: 5.0            # 72 targets, none on the test grid's
  offset_deg: 2.5
  score: hold_swing
