# @package _global_
# The one agent from images alone (beyond the paper: its conclusion's "fully image-based state
# feedback controller"): agent_pixels' recipe (DAgger from the two state teachers of its seed, the
# wide head, 20 rounds, the 72-target hold+swing validation) on obs=camera: the body image and an
# overhead camera frame (the fish, its recent path, the heading to hold), the vector only the
# command. No heading error, velocity or yaw rate from a sensor reaches the policy; the teachers
# still read the state (they label, they do not act at test time).
#   fishrl-train experiment=agent_camera seed=0
defaults:
  - /experiment/agent_pixels
  - override /obs: camera
name: agent_camera
