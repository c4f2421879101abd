# fishrl-eval: a policy on an evaluation suite.
#   fishrl-eval policy=outputs/train/<run>/checkpoints/policy.pt eval=yaw_grid
#   fishrl-eval policy=baseline eval=yaw_grid
#   fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre,waypoints,line
defaults:
  - evaluate_schema   # the typed tree (fishrl/configs.py: EvalConfig)
  - _self_
  - eval: yaw_grid        # yaw_grid | yaw_manoeuvre | waypoints | line
  - fish: paper
  - sim: default
  - controller: stroke    # used when policy=baseline

policy: baseline          # 'baseline' or a policy.pt / training run directory
label: null               # name in tables and figures (default: 'baseline' or the run's name)
obs_mode: null            # pixels | state for the baseline (default: state); a checkpoint brings its own
torch_threads: 1
skip_completed: true   # a multirun job whose status.json says complete is not run again

hydra:
  run:
    dir: outputs/eval/${eval.suite}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/eval/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${eval.suite}
