"""The evaluation API in one namespace, as it was before it moved into `fishrl/eval/` (rollout,
metrics, suites, policies, validation): `from fishrl.evaluate import yaw_grid` keeps working."""

from fishrl.eval.metrics import (
    FAILED_GRID,
    grid_rows,
    grid_targets_deg,
    paths_summary,
    robustness_summary,
    settling_metrics,
    validation_score,
    yaw_grid_summary,
)
from fishrl.eval.policies import actor_policy, baseline_policy, policy_from_checkpoint
from fishrl.eval.rollout import Policy, Rollout, run_policy
from fishrl.eval.suites import (
    SUITES,
    case_names,
    evaluate,
    line,
    observation_for,
    robustness,
    suite_rollout,
    waypoints,
    write_world_videos,
    yaw_grid,
    yaw_manoeuvre,
    yaw_task,
)
from fishrl.eval.validation import validate_policy

__all__ = [
    "FAILED_GRID",
    "SUITES",
    "Policy",
    "Rollout",
    "actor_policy",
    "baseline_policy",
    "case_names",
    "evaluate",
    "grid_rows",
    "grid_targets_deg",
    "line",
    "observation_for",
    "paths_summary",
    "policy_from_checkpoint",
    "robustness",
    "robustness_summary",
    "run_policy",
    "settling_metrics",
    "suite_rollout",
    "validate_policy",
    "validation_score",
    "waypoints",
    "write_world_videos",
    "yaw_grid",
    "yaw_grid_summary",
    "yaw_manoeuvre",
    "yaw_task",
]
