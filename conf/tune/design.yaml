# @package _global_
# The fish's design study (fishrl-design): Optuna's NSGA-II over what a builder chooses, three
# objectives at once: forward speed and turning rate up, electrical energy per metre down.
#   fishrl-design -m +tune=design                          # 200 trials, in memory
#   python -m fishrl.design multirun/design/<time> --out docs/design
# Each trial is one design measured under the same gaits (fishrl/design.py). The ranges are the
# schema's (fishrl/config/design.py): each link 3-7 cm of a 15 cm body, k_m, b_m, c_m 0.5-2 x
# Table 1's, the supply 10-25 V.
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: nsgaii

hydra:
  sweeper:
    direction: [maximize, maximize, minimize]
    study_name: design
    storage: null
    n_trials: 200
    n_jobs: 20              # a generation of NSGA-II asked at a time (its population_size below)
    sampler:
      seed: 0
      population_size: 20
    params:
      design.head_share: interval(0.0, 1.0)
      design.body_share: interval(0.0, 1.0)
      design.k_m_scale: interval(0.5, 2.0)
      design.b_m_scale: interval(0.5, 2.0)
      design.c_m_scale: interval(0.5, 2.0)
      design.supply_v: interval(10.0, 25.0)
