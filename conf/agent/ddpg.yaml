# DDPG (Table 1, Algorithm 1). Actor: CNN (8x8, stride 2, max pool) + vector -> MLP 300x400 -> tanh*V_max.
# agent=td3 and agent=sac start from this file (fishrl/agents/: ddpg.py, td3.py, sac.py).
algorithm: ddpg
actor:
  conv_channels: 8
  kernel: 8
  stride: 2
  pool: 4
  hidden: [300, 400]
critic:
  hidden: [300, 400]
  input: state           # state (privileged: vector + psi, psi_dot) | observation
exploration:             # noise on the action (V): Ornstein-Uhlenbeck (the paper) | gaussian
  process: ou
  variance: 0.8          # sigma^2 (Table 1), sigma = 0.894 V per action step
  theta: 0.15
  dt: 1.0
  eps_init: 1.0
  eps_end: 1.0
  annealing_frames: 1
gamma: 0.99
tau: 0.001               # target smoothing (zeta)
lr_actor: 1.0e-4
lr_critic: 1.0e-3
lr_end: 1.0              # the learning rates' share at lr_annealing_frames (linear from 1; 1.0: constant)
lr_annealing_frames: 1000000
batch_size: 128
utd_ratio: 1.0           # gradient updates per env step (one per action step)
loss_function: l2
reward_scale: 1.0        # multiplies rewards inside the loss only
weight_decay: 0.0
compile: false           # torch.compile the whole update as one graph (~5x updates/s for 64x64 nets; ~30 s to compile)
