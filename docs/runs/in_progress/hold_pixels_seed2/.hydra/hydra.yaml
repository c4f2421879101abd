hydra:
  run:
    dir: /work/runs/pxddpg/hold_pixels_seed2
  sweep:
    dir: multirun/train/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  launcher:
    _target_: hydra._internal.core_plugins.basic_launcher.BasicLauncher
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params: null
  help:
    app_name: fishrl-train
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: "fishrl-train: DDPG (TorchRL; TD3 and SAC beside it) steering the soft\
      \ SCP fish of Rajendran & Zhang (2022).\n\nPresets, experiment=...\n  debug\
      \             seconds: the pixel pipeline end to end on tiny settings (CI)\n\
      \  hold              recommended: reach any heading and hold it within 5 deg\
      \ (obs=state, ~15 min\n                    here; the hold reward + an abs(theta_e)\
      \ term of weight 8)\n  hold_pixels       hold from the image (the paper's obs=pixels\
      \ and CNN actor; DDPG, ~2 h here)\n  hold_pixels_fast  the same CNN actor taught\
      \ by the shipped hold policy of its seed (DAgger on\n                    its\
      \ actions, fishrl/distill.py; ~20 min here, seeds 0-4; settles like it,\n  \
      \                  holds in 4 of 5 seeds, swings more after settling)\n  agent\
      \             the paper's one agent for Figs 7-10: hold + path_follow's speed\
      \ term and\n                    moving targets, validated on hold + waypoints\
      \ + line together\n  path_follow       a yaw policy for waypoints and lines:\
      \ moving targets, pays for speed (~15 min)\n  paper             Table 1 as printed\
      \ (pixels, 300 s episodes, 5000 episodes; ~1.5 h here)\n  fast_yaw         \
      \ ~11 min here: the paper's reward from the joint angles (obs=state), 16 fish\n\
      \  fast_yaw_pixels   ~25 min here: fast_yaw with the paper's observation and\
      \ CNN actor\nThe studies' presets, experiment=ablations/...: fast_yaw_hold (no\
      \ early termination), yaw_hold\n  (the hold reward) and its ablations yaw_hold_quiet,\
      \ yaw_hold_slow_actor, yaw_hold_lr_anneal,\n  yaw_hold_short_horizon, yaw_hold_l1,\
      \ yaw_hold_l1_strong, yaw_hold_l1_strongest (end noise / 5,\n  actor lr / 2,\
      \ both lr falling to / 10, gamma 0.95, an abs(theta_e) weight of 2, 4 or 16);\n\
      \  agent_commanded (agent with a commanded speed: hold episodes v* = 0, go episodes\
      \ v* = 2 cm/s),\n  agent_commanded_cruise and agent_commanded_brisk (go at v*\
      \ = 0.3 or 0.6 cm/s, Q_v = 4),\n  agent_commanded_pixels_fast and agent_commanded_cruise_pixels_fast\
      \ (the CNN actor, taught by\n  the state policy of its seed); agent_commanded_distilled\
      \ (one actor taught by two teachers:\n  the hold preset's policy in hold episodes,\
      \ agent_commanded's in go episodes) and\n  agent_commanded_distilled_pixels_fast\
      \ (the CNN actor taught by the same two);\n  hold_pixels_fast_wide (hold_pixels_fast\
      \ with a 256 x 256 head after the paper's CNN).\nRenamed on 2026-12-17, the\
      \ old names still work: yaw_hold_l1_stronger -> hold, yaw_hold_pixels\n  ->\
      \ hold_pixels, yaw_hold_pixels_fast -> hold_pixels_fast, paper_yaw -> paper,\
      \ and the studies'\n  -> ablations/<name>.\n\nGroups, group=option\n  fish:\
      \ paper | twitchy_damped     sim: default          task: yaw | waypoints | line\n\
      \  reward: paper | paper_text | paper_inputs | no_alpha | hold | swim    obs:\
      \ pixels | state\n  env: default | randomized   agent: ddpg | td3 | sac   collector:\
      \ default   buffer: memory | memmap\n  logger: csv | tensorboard | mlflow |\
      \ wandb | none    debug: default (tiny settings)\n\nAny key: key=value (fishrl-train\
      \ experiment=hold --cfg job prints them all).\ndevice=cpu|cuda|auto, seed=N,\
      \ resume=auto|<run dir>. Sweeps: fishrl-train -m seed=0,1,2\nhydra/launcher=joblib|submitit_local|submitit_slurm.\
      \ Docs: README.md, docs/reproduction.md."
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: RUN
  searchpath: []
  callbacks: {}
  output_subdir: null
  overrides:
    hydra:
    - hydra.run.dir=/work/runs/pxddpg/hold_pixels_seed2
    - hydra.mode=RUN
    task:
    - experiment=hold_pixels
    - seed=2
    - torch_threads=1
    - progress_bar=false
  job:
    name: train
    chdir: null
    override_dirname: progress_bar=false,torch_threads=1
    id: ???
    num: ???
    config_name: train
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys:
        - experiment
        - resume
        - seed
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/wt_px
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: fishrl.conf
      schema: pkg
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: /work/runs/pxddpg/hold_pixels_seed2
    choices:
      debug: null
      experiment: hold_pixels
      logger: csv
      buffer: memory
      collector: default
      agent: ddpg
      env: default
      obs: pixels
      reward: hold
      task: yaw
      schema/task@task: yaw
      sim: default
      fish: paper
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: basic
      hydra/output: default
  verbose: false
