# fishrl-train: DDPG (or TD3, SAC) on the batched fish env. The defaults list is the table of contents.
#   fishrl-train experiment=debug | hold | hold_fast | hold_pixels | hold_pixels_distilled | agent | paper | ...
defaults:
  - train_schema   # the typed tree (fishrl/configs.py: TrainConfig): wrong keys and types stop here
  - _self_
  - fish: paper          # model parameters (Table 1 as printed)          -> fishrl/physics/params.py
  - sim: default         # time step, integrator, precision, backend     -> fishrl/physics/params.py
  - task: yaw            # yaw | waypoints | line                          -> fishrl/tasks/
  - reward: paper        # Eq 22 weights: paper | paper_inputs | no_alpha  -> fishrl/reward.py
  - obs: pixels          # pixels (image + vector) | state                 -> fishrl/envs/core.py
  - env: default         # fish per batched env, episode length, randomization -> fishrl/envs/
  - agent: ddpg          # ddpg | td3 | sac: networks, Table 1 settings     -> fishrl/agents/
  - collector: default   # frames per batch, total frames, random warm-up  -> fishrl/train.py
  - buffer: memory       # replay storage: memory | memmap                 -> fishrl/train.py
  - logger: csv          # csv | tensorboard | mlflow | wandb | none       -> fishrl/run/tracking.py
  - experiment: null     # a preset: debug, hold, hold_pixels, ...; the studies' in ablations/
  - debug: null          # tiny settings for smoke tests

name: ${task.name}_${obs.mode}   # experiment name in the trackers
seed: 0
torch_threads: 1       # on 2-core machines one thread per process is often several times faster
skip_completed: true   # a multirun job whose status.json says complete is not run again
progress_bar: true
resume: null           # auto (latest good checkpoint in run_dir) | a run directory | a training_state.pt
checkpoint:
  interval_frames: 10000   # policy.pt + training_state.pt every this many env frames (and at the end)
validation:               # a deterministic yaw grid (suite=paths: square + line) with the current actor -> eval/* + policy_best.pt
  interval_frames: 0       # every this many env frames; 0: off
  step_deg: 10.0
  offset_deg: 5.0          # -175..175: between fishrl-eval's test targets (-170..180), so selection never sees them
  duration_s: 60.0
distill:
  teacher: null            # an obs=state policy_best.pt: DAgger on its actions instead of RL (fishrl/distill.py)

hydra:
  output_subdir: null   # .hydra/ is written by the job once it holds the folder's lock (fishrl/run/job.py)
  help:
    app_name: fishrl-train
    template: |-
      fishrl-train: DDPG (TorchRL; TD3 and SAC beside it) steering the soft SCP fish of Rajendran & Zhang (2022).

      Presets, experiment=...
        debug             seconds: the pixel pipeline end to end on tiny settings (CI)
        hold              recommended: reach any heading and hold it within 5 deg (obs=state, ~15 min
                          here; the hold reward + an abs(theta_e) term of weight 8)
        hold_fast         hold in 100k frames (~75 s here): higher learning rates, 3-step returns, a
                          reward for the hold band (reward.hold_bonus); holds in 5 of 5 seeds
        hold_pixels       hold from the image (the paper's obs=pixels and CNN actor; DDPG, ~2 h here)
        hold_pixels_distilled  the same CNN actor taught by the shipped hold policy of its seed
                          (DAgger on its actions, fishrl/distill.py; 17-21 min here, seeds 0-4)
        agent_pixels      the one agent from the image: the CNN actor taught by the hold and go
                          policies of its seed (DAgger, 20 rounds, ~10 min here)
        agent_pixels_hold_fast  agent_pixels taught by hold_fast's hold policy of its seed, 2,000
                          Adam steps a round (21-26 min here); every target in 5 of 5 seeds
        agent_camera      the one agent from images alone (obs=camera: the body image and an overhead
                          camera frame, the vector only the command; no sensor; beyond the paper)
        agent             the paper's one agent for Figs 7-10: hold + path_follow's speed term and
                          moving targets, validated on hold + waypoints + line together
        agent_rl          the one agent by RL alone: hold and go episodes, the hold band's bonus
                          (DDPG on the state, ~7 min here)
        path_follow       a yaw policy for waypoints and lines: moving targets, pays for speed (~15 min)
        paper             Table 1 as printed (pixels, 300 s episodes, 5000 episodes; ~1.5 h here)
        fast_yaw          ~11 min here: the paper's reward from the joint angles (obs=state), 16 fish
        fast_yaw_pixels   ~25 min here: fast_yaw with the paper's observation and CNN actor
      The studies' presets, experiment=ablations/...: fast_yaw_hold (no early termination), yaw_hold
        (the hold reward) and its ablations yaw_hold_quiet, yaw_hold_slow_actor, yaw_hold_lr_anneal,
        yaw_hold_short_horizon, yaw_hold_l1, yaw_hold_l1_strong, yaw_hold_l1_strongest (end noise / 5,
        actor lr / 2, both lr falling to / 10, gamma 0.95, an abs(theta_e) weight of 2, 4 or 16);
        agent_commanded (agent with a commanded speed: hold episodes v* = 0, go episodes v* = 2 cm/s),
        agent_commanded_cruise and agent_commanded_brisk (go at v* = 0.3 or 0.6 cm/s, Q_v = 4),
        agent_commanded_pixels_fast and agent_commanded_cruise_pixels_fast (the CNN actor, taught by
        the state policy of its seed); agent_commanded_distilled (one actor taught by two teachers:
        the hold preset's policy in hold episodes, agent_commanded's in go episodes) and
        agent_commanded_distilled_pixels_fast (the CNN actor taught by the same two);
        agent_rl_bonus_in_hold (agent_rl with the hold band's bonus in hold episodes only);
        hold_pixels_fast (the first fast pixel route: a 64 x 64 head, 10 rounds) and
        hold_pixels_fast_wide (a 256 x 256 head, 10 rounds; hold_pixels_distilled runs it 20);
        hold_pixels_1m (hold_pixels over 1M frames, every validated actor kept; ~4.5 h a seed here,
        ~2.3 h on two threads; holds 36/36 in three seeds of three).

      Groups, group=option
        fish: paper | twitchy_damped | design_fast   sim: default   task: yaw | waypoints | line
        reward: paper | paper_text | paper_inputs | no_alpha | hold | swim    obs: pixels | state | camera
        env: default | randomized   agent: ddpg | td3 | sac   collector: default   buffer: memory | memmap
        logger: csv | tensorboard | mlflow | wandb | none    debug: default (tiny settings)

      Any key: key=value (fishrl-train experiment=hold --cfg job prints them all).
      device=cpu|cuda|auto, seed=N, resume=auto|<run dir>. Sweeps: fishrl-train -m seed=0,1,2
      hydra/launcher=joblib|submitit_local|slurm|ray|ray_cluster (pip install -e '.[ray]');
      Optuna over three knobs: +tune=yaw_hold (pip install -e '.[optuna]'; needs validation on).
      Docs: README.md, docs/reproduction.md.
  run:
    dir: outputs/train/${path_safe:${name}}/${now:%Y-%m-%d_%H-%M-%S}   # name=../../X stays in outputs/train
  sweep:
    dir: multirun/train/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    name: train          # the log file's name (<name>.log)
    config:
      override_dirname:
        exclude_keys: [experiment, resume]   # the seed stays in the name (0_seed=0): a seed added later gets its own folder
