# @package _global_
# The one agent with a commanded speed (docs/reproduction.md, "One agent"): each training
# episode asks a fish to hold (v* = 0) or to go (v* = 2 cm/s, the paper's), and the observation's
# speed_target says which. The yaw suites ask the policy to hold, the waypoint and line suites to go
# (its checkpoint records both). Why: in this model no gait swims faster than ~0.08 cm/s within a
# 10 deg peak-to-peak heading swing, and the square needs ~0.2 cm/s, so one behaviour cannot both
# hold within 5 deg and reach four waypoints in 600 s (experiment=agent, two seeds: it compromised).
#   fishrl-train experiment=ablations/agent_commanded
# experiment=agent (hold + reward=swim + moving targets + validation.suite=agent) with
#   task.speed_command       hold | go per episode, half and half; only go episodes move their target
#   Q_v = 2                  four times agent's, so that a go episode swims (hold episodes pay Q_v v^2)
#   terminate_on_speed off   v_total >= v* would end every hold episode at once (v* = 0)
defaults:
  - /experiment/agent
name: agent_commanded
reward:
  Q: [2.0, 0.05, 0.0, 2.0]      # theta, omega, alpha, v_total
task:
  terminate_on_speed: false     # the paper's rule ends an episode at v_total >= v*: a hold's v* is 0
  speed_command:
    enabled: true
    hold: 0.0
    go: 2.0
    go_prob: 0.5
    hold_retargets: false
