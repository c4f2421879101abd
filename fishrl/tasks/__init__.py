"""Tasks (SPEC "Tasks"): yaw control, waypoint following, line following.

`make_task(cfg, batch_size)` builds one from the Hydra group `task` (its `name` picks the class).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, cast

from fishrl.config import TASK_SCHEMAS, TargetOutputs, TaskConfig, from_mapping
from fishrl.tasks.base import TASKS, Task, wrap_angle
from fishrl.tasks.line import LineTask  # each module registers its task in TASKS
from fishrl.tasks.waypoints import WaypointsTask
from fishrl.tasks.yaw import YawTask


def task_config(cfg: TaskConfig | Mapping[str, Any] | None) -> TaskConfig:
    """A typed task config; a mapping (gymnasium kwargs, suites) picks its schema by `name`."""
    if isinstance(cfg, TaskConfig):
        return cfg
    data = dict(cfg or {})
    return from_mapping(TASK_SCHEMAS.lookup(data.get("name", "yaw")), data, "task")


def make_task(cfg: TaskConfig | Mapping[str, Any] | None, batch_size: int) -> Task:
    cfg = task_config(cfg)
    build = cast(Callable[[int, TaskConfig], Task], TASKS.lookup(cfg.name))  # each task's (batch_size, cfg)
    return build(batch_size, cfg)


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
