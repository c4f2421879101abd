# @package _global_
# ablations/agent_commanded with a go speed the model reaches (docs/reproduction.md,
# "One agent"): v* = 0.3 cm/s instead of 2 (the fastest open-loop gait within 20 deg of swing is
# ~0.55 cm/s, the square needs ~0.2), Q_v = 4 so that swimming still pays (0.36 at rest, 0 at
# cruise). Why: with v* = 2 a go episode's speed term (~6 a step) dwarfs a hold episode's heading
# terms (~0.7 at 5 deg), and the shared critic resolves the hold's last degrees poorly: the two
# agent_commanded seeds held 2 and 4 of 36 targets while they reached every waypoint.
#   fishrl-train experiment=ablations/agent_commanded_cruise
defaults:
  - /experiment/ablations/agent_commanded
name: agent_commanded_cruise
reward:
  Q: [2.0, 0.05, 0.0, 4.0]      # theta, omega, alpha, v_total
task:
  speed_command:
    go: 0.3
