# @package _global_
# Between ablations/agent_commanded and agent_commanded_cruise (docs/reproduction.md,
# "One agent"): go episodes at v* = 0.6 cm/s (about the fastest open-loop gait, 0.63 within 30 deg
# of swing), Q_v = 4: a go fish at rest costs 1.44 a step, against 8 in agent_commanded (whose hold
# swung 11-15 deg) and 0.36 in agent_commanded_cruise (which held but swam less).
#   fishrl-train experiment=ablations/agent_commanded_brisk
defaults:
  - /experiment/ablations/agent_commanded
name: agent_commanded_brisk
reward:
  Q: [2.0, 0.05, 0.0, 4.0]      # theta, omega, alpha, v_total
task:
  speed_command:
    go: 0.6
