# Ablation: ten times the yaw inertia and damping, the two numbers that make yaw twitchy.
defaults:
  - paper
  - _self_
J_z: 0.035
K_M: 0.0105
