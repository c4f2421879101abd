# @package _global_
# The commanded-speed agent (ablations/agent_commanded: hold | go per episode, v* observed) as one
# actor taught by two teachers (docs/reproduction.md, "One agent"): DAgger on the actions
# of the hold preset's policy in hold episodes (docs/runs/yaw_hold_l1_stronger_seed*, shown its own
# v* = 2 cm/s) and of agent_commanded's policy in go episodes (docs/runs/agent/agent_commanded_seed*),
# both of the same seed. Why: trained by DDPG on both modes, one actor trades its hold for its swim
# (agent_commanded swims and does not hold, _cruise holds and swims less); each teacher does one.
#   fishrl-train experiment=ablations/agent_commanded_distilled seed=0
# Its training is the teachers' (counted apart in the card's `teacher` and `hold_teacher`) plus this.
# Five seeds (docs/runs/agent/agent_commanded_distilled_seed*): every one-agent target in 5 of 5 on the
# test suites: 36/36 settled, 180 deg in 2.5-3.0 s, swing 8.5-10.0 deg, held 34-36 (mean 35.6),
# 9-11 waypoints in 600 s, every line start within 1.14 cm.
defaults:
  - /experiment/ablations/agent_commanded
name: agent_commanded_distilled
agent:
  actor:
    hidden: [256, 256]     # the student holds two behaviours: at 64 x 64 (the teachers') seed 0's action
                           # error was 1.5e-3 V_max^2 after 9 rounds, its validation swing 10.5-13.3 deg over
                           # rounds 3-9; at 256 x 256 5.6e-4 (2.2e-4 after 20) and 8.3-11.4 deg
env:
  num_envs: 64             # a round is 64 fish x 128 steps: one 60 s episode each, half hold, half go
collector:
  frames_per_batch: 64     # unused by distillation; a multiple of env.num_envs as every run's
distill:
  teacher: docs/runs/agent/agent_commanded_seed${seed}/checkpoints/policy_best.pt
  hold_teacher: docs/runs/yaw_hold_l1_stronger_seed${seed}/checkpoints/policy_best.pt
  iterations: 20
  updates_per_iteration: 4000
  batch_size: 256
  dataset_size: 400000     # room for every round (20 x 8,192 = 164k frames)
  lr_end: 0.05
  hold_weight: 4.0         # steps within 10 deg of the target count 4x: a hold needs its last degrees exact
validation:
  line_tolerance_cm: 1.0   # a converged line scores 1, so the hold decides between rounds that swim and
                           # converge (seed 0 without it kept round 2 of 20: line 0.28 cm, swing 12.3 deg,
                           # over round 9: 0.56 cm, 8.3 deg); half the line target (2 cm), since the test's
                           # starts are not the validation's (at 2 cm seed 9 kept a round whose validation
                           # line ended 1.87 cm off and whose test line 2.32 cm; seeds 0-4 keep the same round)
