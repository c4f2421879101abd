# @package _global_
# The recommended hold preset (docs/reproduction.md, "A policy that holds"): yaw_hold with an
# abs(theta_e) reward term of weight 8 (reward.heading_abs = 8, four times yaw_hold_l1's; at 180 deg
# the added term is 1.3x the quadratic one), so the last degrees of a hold are worth resolving.
# Keeps the validation that holds best (validation.score = hold). Beyond Eq 22.
# Over 5 seeds: 36/36 settled, abs(mean SSE) <= 5 deg at 36/36, swing 8.8 deg, 35.6/36 held.
#   fishrl-train experiment=yaw_hold_l1_stronger
defaults:
  - yaw_hold_l1
name: yaw_hold_l1_stronger
reward:
  heading_abs: 8.0
validation:
  score: hold
