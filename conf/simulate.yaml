# fishrl-simulate: the fish model open loop.
#   fishrl-simulate input=file input.path=U.csv duration=20 precision=float64 out=T.csv
defaults:
  - simulate_schema   # the typed tree (fishrl/configs.py: SimulateConfig)
  - fish: paper        # model parameters (Table 1 as printed)
  - sim: default       # time step, integrator, backend
  - input: step        # open-loop input: step | square | sine | file
  - _self_

duration: 20.0         # simulated time (s)
precision: float32     # float32 | float64
pose: [0.0, 0.0, 0.0]  # initial x (cm), y (cm), theta (rad); the fish starts at rest
out: null             # CSV path (null: <run folder>/trajectory.csv); its PNG is written beside it
plot: true
render: false          # true: also an animation (GIF) of path | observation and a contact sheet
torch_threads: 1

hydra:
  job:
    name: simulate          # the log file's name (<name>.log)
  help:
    app_name: fishrl-simulate
    template: |-
      fishrl-simulate: the fish model (Eqs 1-18) open loop; writes a CSV row per physics step and a PNG.

      Inputs, input=...
        step     a voltage step from rest (default: 25 V on u2)
        square   a square wave (one_sided=true: strokes that turn the fish)
        sine     a sine on u1, u2 or both
        file     a CSV with columns t,u1,u2 (input.path=U.csv)

      Groups, group=option
        fish: paper | twitchy_damped | design_fast   sim: default

      Keys: duration=20 precision=float32|float64 pose=[x,y,theta] out=T.csv render=true (GIF)
      Any key: key=value (--cfg job prints them all).
  run:
    dir: outputs/simulate/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/simulate/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
