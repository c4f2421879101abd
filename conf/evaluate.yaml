# fishrl-eval: a policy on an evaluation suite.
#   fishrl-eval policy=outputs/train/<run>/checkpoints/policy.pt eval=yaw_grid
#   fishrl-eval policy=baseline eval=yaw_grid
#   fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre,waypoints,line
defaults:
  - evaluate_schema   # the typed tree (fishrl/configs.py: EvalConfig)
  - _self_
  - eval: yaw_grid        # yaw_grid | yaw_manoeuvre | waypoints | line | robustness
  - fish: paper
  - sim: default
  - controller: stroke    # used when policy=baseline

policy: baseline          # 'baseline' or a policy.pt / training run directory
label: null               # name in tables and figures (default: 'baseline' or the run's folder name;
                          # card: <experiment>[_<obs>][_<algorithm>]_<reward>_<term|hold>_seed<N> from card.json)
obs_mode: null            # pixels | state for the baseline (default: state); a checkpoint brings its own
torch_threads: 1
render: false            # true: also <suite>.gif and <suite>.mp4, world views of four cases spread over the suite
skip_completed: true   # a multirun job whose status.json says complete is not run again
other_fish: false      # true: evaluate on this fish even where the checkpoint records another it was trained on

hydra:
  output_subdir: null   # .hydra/ is written by the job once it holds the folder's lock (fishrl/run/job.py)
  job:
    name: eval_cli          # the log file's name (<name>.log)
  help:
    app_name: fishrl-eval
    template: |-
      fishrl-eval: a trained policy or the classical baseline on an evaluation suite (Figs 7-10).

      policy=baseline | <training run dir> | <policy.pt or policy_best.pt>

      Suites, eval=...
        yaw_grid        Figs 8-9: from theta = 0 to every target in (-180, 180] deg, 60 s, one batch
        yaw_manoeuvre   Fig 7: from -178 deg to 0 deg
        waypoints       Fig 10A: four waypoints on a square, visited cyclically, 600 s
        line            Fig 10B: the x axis from five start poses, 300 s
        robustness      the yaw grid on fish scaled x0.5..x2 (J_z+K_M, muscle tau, thrust), one batch

      Groups, group=option
        fish: paper | twitchy_damped | design_fast   sim: default   controller: stroke | stroke_fast (the baseline)

      label=<name> names the policy in tables and figures; label=card takes it from the run's
      card.json (<experiment>[_<obs>][_<algorithm>]_<reward>_<term|hold>_seed<N>; fishrl-figures
      pools the seeds), so that one multirun evaluates many runs: fishrl-eval -m policy=<run>,<run>
      label=card eval=yaw_grid. A policy whose checkpoint records its fish is evaluated on that fish:
      another is refused unless other_fish=true.

      Any key: key=value (--cfg job prints them all). All suites at once:
      fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre,waypoints,line
  run:
    dir: outputs/eval/${eval.suite}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/eval/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${eval.suite}
