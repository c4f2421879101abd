# @package _global_
# Optuna over three knobs of the hold preset (an optional extra: pip install -e '.[optuna]'):
#   fishrl-train -m experiment=ablations/yaw_hold +tune=yaw_hold                      # 16 trials, 2 at a time
#   fishrl-train -m experiment=debug +tune=yaw_hold hydra.sweeper.n_trials=2 \
#     validation.interval_frames=48 validation.duration_s=10                # a 1-minute try
# Each trial is one training run; its objective is what fishrl-train returns: minus the best
# validation's score by validation.score (by default the yaw grid's average abs(theta_e) in deg,
# with validation.score=hold its last 30 s' worst: lower is better either way).
# Optuna's TPE sampler, seeded; trials in multirun/<date>/<time>/<n>_*/ as usual, and the best in
# optimization_results.yaml beside them. The study lives in memory (storage: null): a stopped study
# starts again from its first trial.
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe
  - override /hydra/launcher: joblib

hydra:
  sweeper:
    direction: minimize
    study_name: yaw_hold
    storage: null
    n_trials: 16
    n_jobs: 2               # trials asked of Optuna at a time, run by the joblib launcher below
    sampler:
      seed: 0
    params:
      agent.exploration.eps_end: interval(0.02, 0.5)      # final OU noise scale (x 4 V)
      agent.lr_actor: tag(log, interval(1.0e-5, 1.0e-3))
      reward.Q.1: interval(0.0, 1.0)                      # the yaw-rate weight Q_omega
  launcher:
    n_jobs: 2
