# @package _global_
# ablations/agent_commanded_cruise from the image, by the fast pixel route: the
# CNN actor taught by DAgger on the actions of the shipped cruise state policy of the same seed,
# with its commanded speeds (the teacher must have been trained on them: distill checks).
#   fishrl-train experiment=ablations/agent_commanded_cruise_pixels_fast seed=0
defaults:
  - /experiment/ablations/agent_commanded_pixels_fast
name: agent_commanded_cruise_pixels_fast
reward:
  Q: [2.0, 0.05, 0.0, 4.0]      # theta, omega, alpha, v_total (the teacher's; a student learns no reward)
task:
  speed_command:
    go: 0.3
distill:
  teacher: docs/runs/agent/agent_commanded_cruise_seed${seed}/checkpoints/policy_best.pt
