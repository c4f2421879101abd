fish:
  l1: 5.0
  l2: 5.0
  l3: 5.0
  M_f: 10.0
  M_x: 0.85
  M_y: 1.25
  J_z: 0.0035
  K_D: 0.5
  K_Da: 0.0007
  K_L: 2.17
  K_j1: 0.004
  K_j2: 0.05
  K_M: 0.00105
  K_M1: 0.25
  K_M2: 0.25
  M_m: 0.05
  R_m: 8.0
  C_th: 0.5
  lam: 0.85
  k_m: 1.65
  b_m: 1.1
  c_m: 0.03
  T0: 25.0
  V_max: 25.0
  psi_dot_eps: 0.05
sim:
  t_s: 0.01
  t_a: 0.5
  integrator: rk4
  precision: float32
  backend: auto
  num_threads: 1
  angle_of_attack: atan2
  heating: per_muscle
task:
  name: yaw
  threshold_deg: 10.0
  terminate_on_target: true
  terminate_on_speed: true
  targets:
    omega: 0.0
    alpha: 0.0
    speed: 2.0
  target_deg: 0.0
  targets_deg: null
  init_theta_deg: null
  init_range_deg:
  - -180.0
  - 180.0
reward:
  eta: 1.212e-07
  Q:
  - 2.0
  - 0.05
  - 2000.0
  - 0.01
  R:
  - 0.001
  - 0.0
  - 0.001
  - 0.0
  effort_on: voltages
obs:
  mode: pixels
  size: 128
  rho: 5.0
  filler: numba
  shape:
    tail_tip: 0.15
    tail_mid: 0.45
    tail_joint: 1.2
    body_mid: 1.9
    head_joint: 2.1
    head_mid: 1.8
    head_tip: 1.1
    nose: 0.9
    tail_fin: 0.6
    points: 96
env:
  num_envs: 1
  t_total: 300.0
  seed: 0
agent:
  actor:
    conv_channels: 8
    kernel: 8
    stride: 2
    pool: 4
    hidden:
    - 300
    - 400
  critic:
    hidden:
    - 300
    - 400
    input: state
  exploration:
    variance: 0.8
    theta: 0.15
    dt: 1.0
    eps_init: 1.0
    eps_end: 1.0
    annealing_frames: 1
  gamma: 0.99
  tau: 0.001
  lr_actor: 0.0001
  lr_critic: 0.001
  batch_size: 128
  utd_ratio: 1.0
  loss_function: l2
  reward_scale: 1.0
  weight_decay: 0.0
  compile: true
collector:
  frames_per_batch: 1
  total_frames: 3000000
  init_random_frames: 128
  total_episodes: 5000
buffer:
  size: 1000000
  storage: memmap
  scratch_dir: null
  checkpoint: true
logger:
  backend: csv
  project: fishrl
  interval_frames: 2000
  mlflow_uri: null
  wandb_mode: offline
checkpoint:
  interval_frames: 20000
validation:
  interval_frames: 20000
  step_deg: 10.0
  offset_deg: 5.0
  duration_s: 60.0
name: paper_yaw
seed: 0
torch_threads: 2
skip_completed: true
progress_bar: false
resume: auto
device: cpu
