"""What every task does: sample the initial pose, give the target heading, decide termination.

A task object holds the per-fish task state of a batch (e.g. the current waypoint) and is driven
by the environment: `reset(mask)` at episode starts, `target_heading(pose)` after every action
step (it may advance internal state, e.g. switch waypoints), `terminated(...)` after the reward.
"""

from __future__ import annotations

import math

import torch

from fishrl.config import TargetOutputs
from fishrl.errors import ConfigError
from fishrl.registry import Registry

TASKS: Registry[type[Task]] = Registry("task.name", "task=yaw|waypoints|line", stamp="name")  # @TASKS.add


MAX_POSITION_CM = 1e5  # a start a kilometre out: beyond it float32 positions lose the fish's scale


def heading_deg(name: str, theta) -> float:
    """A reset option's heading (rad), wrapped to [-180, 180] deg: any finite angle is a heading
    (1e300 rad, unwrapped, became a NaN observation and a physics fault on the first step)."""
    value = float(theta)
    if not math.isfinite(value):
        raise ConfigError(f"reset option {name} = {theta!r} must be a finite angle in radians.")
    return math.degrees(math.remainder(value, 2 * math.pi))


def pose_deg(pose) -> list[float]:
    """A reset option's (x, y, theta in rad) as the config's [x, y, theta in deg], the heading
    wrapped and the position within MAX_POSITION_CM of the origin."""
    x, y, theta = (float(v) for v in pose)
    if not all(math.isfinite(v) and abs(v) <= MAX_POSITION_CM for v in (x, y)):
        raise ConfigError(
            f"reset option pose = {list(pose)!r}: x and y must be finite cm within +-{MAX_POSITION_CM:g}."
        )
    return [x, y, heading_deg("pose[2]", theta)]


def wrap_angle(angle: torch.Tensor) -> torch.Tensor:
    """Wrap to (-pi, pi]."""
    wrapped = torch.remainder(angle + math.pi, 2 * math.pi) - math.pi
    return torch.where(wrapped == -math.pi, torch.full_like(wrapped, math.pi), wrapped)


class Task:
    """Base class; subclasses fill `initial_pose` and `target_heading`."""

    name = "task"  # each task's, set by @TASKS.add
    reset_options: tuple[str, ...] = ()
    """What `FishGymEnv.reset(options=...)` may set for this task (`config_changes` applies them)."""

    @staticmethod
    def config_changes(options: dict) -> dict:
        """The task config's fields that the reset options (`reset_options`) set."""
        return {}

    def overlay(self) -> dict:
        """What a world view draws of the task (`render.animation.world_panel`'s `waypoints`,
        `line`): the env's render() and the evaluation videos both ask the task."""
        return {"waypoints": None, "line": None}

    def __init__(
        self,
        batch_size: int,
        targets: TargetOutputs,
        threshold_deg: float,
        terminate_on_target: bool,
        terminate_on_speed: bool,
    ) -> None:
        self.batch_size = batch_size
        self.targets = targets
        self.threshold = math.radians(threshold_deg)
        self.terminate_on_target = terminate_on_target
        self.terminate_on_speed = terminate_on_speed
        self.speed_target = torch.full((batch_size,), float(targets.speed), dtype=torch.float64)
        """v* of each fish (cm/s): targets.speed, unless the task commands speeds per episode."""

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        """Reset the task state of the fish in `mask` and return their `(n, 3)` initial poses."""
        raise NotImplementedError

    def target_heading(self, pose: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        """theta* `(B,)` for the `(B, 3)` poses [x, y, theta]; task state advances only for `mask`."""
        raise NotImplementedError

    def terminated(self, heading_error: torch.Tensor, speed: torch.Tensor) -> torch.Tensor:
        """The paper's terminalCondition: |theta_e| <= threshold or v_total >= v* (each a knob)."""
        done = torch.zeros_like(speed, dtype=torch.bool)
        if self.terminate_on_target:
            done |= heading_error.abs() <= self.threshold
        if self.terminate_on_speed:
            done |= speed >= self.speed_target
        return done

    def info(self) -> dict[str, torch.Tensor]:
        """Per-fish task quantities to log (e.g. waypoints reached, cross-track error)."""
        return {}
