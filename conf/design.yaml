# fishrl-design: one design of the fish measured under fixed gaits; -m +tune=design is the study.
#   fishrl-design design.c_m_scale=2 design.supply_v=15
defaults:
  - design_schema      # the typed tree (fishrl/config/design.py: DesignStudyConfig)
  - fish: paper        # the base fish every design changes (Table 1 as printed)
  - sim: default
  - _self_

hydra:
  job:
    name: design
  help:
    app_name: fishrl-design
    template: |-
      fishrl-design: a design of the fish (link lengths, SCP stiffness, damping and thermal constant,
      supply voltage) swims a tail beat and one-sided tail strokes; prints and writes (design.json)
      its forward speed (body lengths/s), turning rate (deg/s) and electrical energy per metre (J/m).

      Keys (defaults: Table 1's fish)
        design.head_share=0.5 design.body_share=0.5   where l1 and l2 lie in their ranges (3-7 cm
                                                      each, l1 + l2 + l3 = 15 cm)
        design.k_m_scale=1 design.b_m_scale=1 design.c_m_scale=1   x Table 1's (0.5-2)
        design.supply_v=25                            the supply voltage (10-25 V)
        gait.period_s=2 gait.duration_s=60 gait.settle_s=20

      The study: fishrl-design -m +tune=design (Optuna NSGA-II, 200 trials), then
        python -m fishrl.design multirun/design/<time> --out docs/design
      Any key: key=value (--cfg job prints them all).
  run:
    dir: outputs/design/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/design/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
