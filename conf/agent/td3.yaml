# TD3 (TorchRL's TD3Loss): DDPG's networks and Table 1's settings, plus twin critics, target policy
# smoothing and a delayed actor; Gaussian exploration (TD3's own) with DDPG's sigma and annealing.
#   fishrl-train experiment=ablations/yaw_hold agent=td3
defaults:
  - ddpg
  - _self_
algorithm: td3
exploration:
  process: gaussian
td3:
  policy_noise: 5.0      # V: TorchRL's 0.2 of a +-1 action, on +-25 V
  noise_clip: 12.5       # V: TorchRL's 0.5
  policy_delay: 2
