# @package _global_
# The one agent from the image, as agent_pixels with two changes, each measured on the seeds that
# miss with it (docs/reproduction.md, "One agent"):
#   hold teacher       hold_fast's policy of its seed, not yaw_hold_l1_stronger's: it swings past
#                      10 deg at fewer targets (3-8 of 36 on the test grid in seeds 0-2 and 4,
#                      against 8-14), which leaves the student room under the swing target
#   2,000 Adam steps   a round (agent_pixels: 1,000): at 1,000 the same teachers held 31 of 36 in
#                      seed 0 and missed the hold and the line in seed 3
# A hold teacher must leave its student room under both hold targets (sweeps/hold_margin.py: at
# most a quarter of the validation grid's targets swinging past 10 deg, 1 in 20 beyond 4 deg over
# the last 30 s); where hold_fast's policy of the seed does not, hold_fast is trained again at
# seed + 100, + 200, ... and the first within both teaches, given on the command line. In seeds
# 0-4 only seed 3's is over (33 of 72 swinging); 103 and 203 are over too, 303 is within:
#   python sweeps/hold_margin.py --first docs/runs/hold_fast/hold_fast_seed{3,103,203,303}/checkpoints/policy_best.pt
#   fishrl-train experiment=agent_pixels_hold_fast seed=3 \
#     distill.hold_teacher=docs/runs/hold_fast/hold_fast_seed303/checkpoints/policy_best.pt
# Five seeds: docs/runs/agent/agent_pixels_hold_fast_seed*.
defaults:
  - /experiment/agent_pixels
name: agent_pixels_hold_fast
distill:
  hold_teacher: docs/runs/hold_fast/hold_fast_seed${seed}/checkpoints/policy_best.pt
  updates_per_iteration: 2000
