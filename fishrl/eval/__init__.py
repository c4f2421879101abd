"""Evaluation (SPEC "Tasks and what the paper reports"), one module per job:

- `rollout`: `Rollout` (per-step records of a batched run) and `run_policy`, the loop that records them;
- `metrics`: a rollout or a table in numbers (settling, the yaw-grid rows and summaries, the paths'
  summary, `validation_score`); numpy and pandas only, so `fishrl-figures` reads them without torch;
- `suites`: the suites (`yaw_grid`, `yaw_manoeuvre`, `waypoints`, `line`, `robustness`), each one batch,
  and `evaluate`, which runs one and writes its tables, trajectories and videos;
- `policies`: policies from a checkpoint, an actor module or the classical controller;
- `validation`: training's validation of the current actor.
"""
