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
  terminate_on_target: false
  terminate_on_speed: false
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
  retarget_prob: 0.03
  speed_command:
    enabled: true
    hold: 0.0
    go: 2.0
    go_prob: 0.5
    hold_retargets: false
reward:
  eta: 1.212e-07
  Q:
  - 2.0
  - 0.05
  - 0.0
  - 2.0
  R:
  - 0.001
  - 0.0
  - 0.001
  - 0.0
  effort_on: voltages
  heading_abs: 8.0
  hold_bonus: 0.0
  hold_deg: 5.0
  hold_bonus_max_speed: .inf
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
  camera:
    frame: ego
    rho: 4.0
    trail_steps: 10
    ray_cm: 15.0
    lag_steps: 1
  temperatures: false
env:
  num_envs: 64
  t_total: 60.0
  seed: 0
  randomize: {}
agent:
  algorithm: ddpg
  actor:
    conv_channels: 8
    kernel: 8
    stride: 2
    pool: 4
    hidden:
    - 256
    - 256
  critic:
    hidden:
    - 64
    - 64
    input: state
  exploration:
    process: ou
    variance: 16.0
    theta: 0.15
    dt: 1.0
    eps_init: 1.0
    eps_end: 0.1
    annealing_frames: 450000
  gamma: 0.99
  tau: 0.005
  lr_actor: 0.0001
  lr_critic: 0.001
  lr_end: 1.0
  lr_annealing_frames: 1000000
  batch_size: 128
  utd_ratio: 1.0
  n_steps: 1
  loss_function: l2
  reward_scale: 100000.0
  weight_decay: 0.0
  compile: true
  td3:
    policy_noise: 5.0
    noise_clip: 12.5
    policy_delay: 2
  sac:
    alpha_init: 1.0
    fixed_alpha: false
    target_entropy: null
    lr_alpha: 0.0003
collector:
  frames_per_batch: 64
  total_frames: 500000
  init_random_frames: 5000
  total_episodes: null
buffer:
  size: 500000
  storage: memory
  scratch_dir: null
  checkpoint: false
  frames_once: true
logger:
  backend: csv
  project: fishrl
  interval_frames: 5000
  plot_interval_s: 60.0
  mlflow_uri: null
  wandb_mode: offline
checkpoint:
  interval_frames: 20000
cluster:
  time_limit_min: 60
  mem_gb: 8
  array_parallelism: 16
validation:
  interval_frames: 20000
  step_deg: 5.0
  offset_deg: 2.5
  duration_s: 60.0
  score: hold_swing
  suite: agent
  waypoints:
  - - 22.6
    - 0.0
  - - 0.0
    - 22.6
  - - -22.6
    - 0.0
  - - 0.0
    - -22.6
  waypoint_starts:
  - - 0.0
    - 0.0
    - 90.0
  - - 0.0
    - 0.0
    - -135.0
  - - 5.0
    - -5.0
    - 0.0
  - - -5.0
    - 5.0
    - 180.0
  waypoints_duration_s: 600.0
  line_poses:
  - - 0.0
    - 7.0
    - 45.0
  - - 0.0
    - -7.0
    - -45.0
  - - 0.0
    - 4.0
    - 180.0
  - - 0.0
    - -8.0
    - -90.0
  line_duration_s: 300.0
  line_tolerance_cm: 2.0
  keep_each: true
distill:
  teacher: docs/runs/agent_seed/seed6/go/checkpoints/policy_best.pt
  hold_teacher: docs/runs/agent_seed/seed6/hold/checkpoints/policy_best.pt
  iterations: 20
  frames_per_iteration: 8192
  updates_per_iteration: 2000
  batch_size: 128
  lr: 0.001
  lr_end: 0.1
  beta_start: 1.0
  beta_decay: 0.5
  action_noise: 0.0
  dataset_size: 200000
  hold_weight: 4.0
  hold_deg: 10.0
  average: 0.0
  aux_weight: 0.0
name: agent_pixels_hold_fast
seed: 6
torch_threads: 2
skip_completed: true
progress_bar: false
resume: null
device: cpu
