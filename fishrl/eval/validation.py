"""Training's validation: the current actor on the run's own observation, without exploration noise."""

from __future__ import annotations

import numpy as np

from fishrl.agents.networks import speed_command_of
from fishrl.config import FishParams, ObsConfig, SimConfig, TaskConfig, ValidationConfig
from fishrl.eval.metrics import paths_summary, yaw_grid_summary
from fishrl.eval.policies import actor_policy
from fishrl.eval.suites import line, suite_rollout, yaw_grid


def validate_policy(
    actor, val: ValidationConfig, fish: FishParams, sim: SimConfig, obs: ObsConfig, task: TaskConfig
) -> dict[str, float]:
    """Training's validation (`val`) with the actor (no exploration noise), on the run's own fish,
    simulator and observation (its image size, scale and outline): the yaw grid (`yaw_grid_summary`,
    and how many targets it holds), or with `validation.suite=paths` the validation square and line
    starts (`paths_summary`). The training task's speed command says what each suite asks (hold on
    the yaw grid, go on the paths); its threshold is the grid's settling band."""
    policy = actor_policy(actor, speed_command_of(task))  # the yaw suites ask to hold, paths to go
    summary: dict[str, float] = {}
    if val.suite in ("paths", "agent"):
        route_task = {"name": "waypoints", "waypoints": val.waypoints, "init_poses": val.waypoint_starts}
        n = len(val.waypoint_starts)
        route = suite_rollout(policy, obs, fish, sim, route_task, n, val.waypoints_duration_s)
        lines, _ = line(policy, obs, fish, sim, val.line_duration_s, task={"init_poses": val.line_poses})
        last_sound = np.maximum(route.first_fault() - 1, 0)  # a fault ends that start's route
        visits = route.frames["waypoints_reached"][last_sound, np.arange(n)]
        summary = paths_summary(visits, lines, len(val.waypoints))
        if val.suite == "paths":
            return summary
    table, _ = yaw_grid(
        policy,
        obs_mode=obs,
        fish=fish,
        sim=sim,
        duration_s=val.duration_s,
        step_deg=val.step_deg,
        threshold_deg=task.threshold_deg,
        offset_deg=val.offset_deg,
    )
    return {**yaw_grid_summary(table), "targets": float(len(table)), **summary}
