# @package _global_
# The one agent from the image: the paper's CNN actor on the 128x128 image + vector, taught by DAgger
# by the two teachers of its seed, as ablations/agent_commanded_distilled_pixels_fast, with the
# recipe that holds from images in hold_pixels_distilled: the wide head (256 x 256 after the CNN)
# and more rounds (16, within the 30-minute budget of the pixel stage on 2 cores; ~94 s a round).
# Every round's student is kept (validation.keep_each), so another round can be chosen by
# scoring them (sweeps/score_rounds.py) without training again.
#   fishrl-train experiment=agent_pixels seed=0
defaults:
  - /experiment/ablations/agent_commanded_distilled_pixels_fast
name: agent_pixels
agent:
  actor:
    hidden: [256, 256]
distill:
  iterations: 16
  dataset_size: 200000     # room for every round (16 x 8,192 = 131k frames)
validation:
  keep_each: true
