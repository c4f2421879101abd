# SAC (TorchRL's SACLoss, v2: twin critics, no value network): DDPG's networks and Table 1's
# settings; the actor's head is a TanhNormal on +-25 V, sampled by the collector (the exploration
# keys are unused) and evaluated by its deterministic action. The entropy coefficient alpha is
# tuned to the target entropy.
#   fishrl-train experiment=ablations/yaw_hold agent=sac
defaults:
  - ddpg
  - _self_
algorithm: sac
sac:
  alpha_init: 1.0
  fixed_alpha: false
  target_entropy: null   # null: TorchRL's 'auto', -dim(action) = -2
  lr_alpha: 3.0e-4
