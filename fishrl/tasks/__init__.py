"""Tasks (SPEC "Tasks"): yaw control, waypoint following, line following.

`make_task(cfg, batch_size)` builds one from the Hydra group `task` (its `name` picks the class).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fishrl.config import build, to_plain
from fishrl.errors import ConfigError
from fishrl.tasks.base import TargetOutputs, Task, wrap_angle
from fishrl.tasks.line import LineConfig, LineTask
from fishrl.tasks.waypoints import WaypointsConfig, WaypointsTask
from fishrl.tasks.yaw import YawConfig, YawTask

TASKS: dict[str, tuple[type[Task], type]] = {
    "yaw": (YawTask, YawConfig),
    "waypoints": (WaypointsTask, WaypointsConfig),
    "line": (LineTask, LineConfig),
}


def task_config(cfg: Mapping[str, Any] | None) -> tuple[type[Task], Any]:
    """The task class its `name` picks and its typed config (unknown names and keys refused)."""
    data = dict(to_plain(cfg) or {"name": "yaw"})
    name = data.pop("name", "yaw")
    if name not in TASKS:
        raise ConfigError(f"task.name = {name!r} is unknown; choose one of {sorted(TASKS)} (task=yaw|waypoints|line).")
    task_cls, cfg_cls = TASKS[name]
    return task_cls, build(cfg_cls, data, "task")


def make_task(cfg: Mapping[str, Any] | None, batch_size: int) -> Task:
    task_cls, task_cfg = task_config(cfg)
    return task_cls(batch_size, task_cfg)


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
