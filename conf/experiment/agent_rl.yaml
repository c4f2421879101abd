# @package _global_
# The one agent by RL alone (no teacher, no weights from another run): ablations/agent_commanded's
# DDPG on the state, hold and go episodes half and half, with the hold band's bonus of hold_fast
# (reward.hold_bonus = 6 while abs(theta_e) < 3 deg), so that the hold episodes pay for the last
# degrees (docs/reproduction.md, "One agent").
#   fishrl-train experiment=agent_rl seed=0
defaults:
  - /experiment/ablations/agent_commanded
name: agent_rl
reward:
  hold_bonus: 6.0
  hold_deg: 3.0
