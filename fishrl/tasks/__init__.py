"""Tasks (SPEC "Tasks"): yaw control, waypoint following, line following.

`make_task(cfg, batch_size)` builds one from the Hydra group `task` (its `name` picks the class).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from fishrl.config import TASK_NAMES, TASK_SCHEMAS, TargetOutputs, TaskConfig, from_mapping
from fishrl.errors import ConfigError
from fishrl.tasks.base import Task, wrap_angle
from fishrl.tasks.line import LineTask
from fishrl.tasks.waypoints import WaypointsTask
from fishrl.tasks.yaw import YawTask

TASKS: dict[str, Callable[[int, Any], Task]] = {  # name -> (batch_size, its config) -> task
    "yaw": YawTask,
    "waypoints": WaypointsTask,
    "line": LineTask,
}


def task_config(cfg: TaskConfig | Mapping[str, Any] | None) -> TaskConfig:
    """A typed task config; a mapping (gymnasium kwargs, suites) picks its schema by `name`."""
    if isinstance(cfg, TaskConfig):
        return cfg
    data = dict(cfg or {})
    name = data.get("name", "yaw")
    if name not in TASK_SCHEMAS:
        raise ConfigError(
            f"task.name = {name!r} is unknown; choose one of {sorted(TASK_NAMES)} (task=yaw|waypoints|line)."
        )
    return from_mapping(TASK_SCHEMAS[name], data, "task")


def make_task(cfg: TaskConfig | Mapping[str, Any] | None, batch_size: int) -> Task:
    cfg = task_config(cfg)
    return TASKS[cfg.name](batch_size, cfg)


__all__ = [
    "TASKS",
    "LineTask",
    "TargetOutputs",
    "Task",
    "WaypointsTask",
    "YawTask",
    "make_task",
    "task_config",
    "wrap_angle",
]
