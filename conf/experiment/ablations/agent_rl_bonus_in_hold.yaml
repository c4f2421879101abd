# @package _global_
# agent_rl with the hold band's bonus paid in hold episodes only (reward.hold_bonus_max_speed = 0:
# where the commanded speed v* is 0). Why: in a go episode the bonus (6 eta within 3 deg) is of the
# order of the speed term it competes with (Q_v (v* - v)^2 is 6.5 eta at 0.2 cm/s), so holding the
# heading pays about as much as swimming, and agent_rl's seed 4 learned to hold and not to go
# (docs/reproduction.md, "By RL alone").
#   fishrl-train experiment=ablations/agent_rl_bonus_in_hold seed=4
defaults:
  - /experiment/agent_rl
name: agent_rl_bonus_in_hold
reward:
  hold_bonus_max_speed: 0.0
# Five seeds (docs/runs/agent_rl/agent_rl_bonus_in_hold_seed*, 365-451 s each): every seed holds and
# swims (seed 4 too); every one-agent target in 4 of 5, seed 2 ending one line start 2.69 cm off.
