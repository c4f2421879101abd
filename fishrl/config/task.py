"""The tasks' schemas (config group `task`): yaw, waypoints and line following."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from omegaconf import MISSING

from fishrl.config.checks import _finite, _require_numbers, _require_poses
from fishrl.errors import ConfigError
from fishrl.registry import Registry


@dataclass
class TargetOutputs:
    """y* = [theta*, omega*, alpha*, v*] (rad, rad/s, rad, cm/s); the SPEC's yaw targets."""

    omega: float = 0.0
    """omega*, the target yaw rate (rad/s)."""
    alpha: float = 0.0
    """alpha*, the target angle of attack (rad)."""
    speed: float = 2.0
    """v*, the target speed (cm/s); with terminate_on_speed an episode ends on reaching it."""


@dataclass
class SpeedCommand:
    """Commanded speed (beyond the paper): each training episode asks a fish to hold (v* = `hold`)
    or to go (v* = `go`); the observation's speed_target says which. A policy trained so is asked to
    hold on the yaw suites and to go on the path suites (its checkpoint records both values), since
    in this model no gait swims faster than ~0.08 cm/s within a 10 deg peak-to-peak heading swing
    (docs/reproduction.md, "One agent")."""

    enabled: bool = False
    """Off: v* = targets.speed in every episode (the paper)."""
    hold: float = 0.0
    """v* (cm/s) of a hold episode and of the yaw suites."""
    go: float = 2.0
    """v* (cm/s) of a go episode and of the waypoint and line suites."""
    go_prob: float = 0.5
    """The share of training episodes that are go episodes (drawn per fish at each reset)."""
    hold_retargets: bool = False
    """Whether hold episodes take part in `retarget_prob` too; false: a hold episode keeps its
    target, as experiment=hold trains, and only go episodes have moving targets."""

    def check(self) -> None:
        for key in ("hold", "go"):
            value = getattr(self, key)
            if not (_finite(value) and value >= 0):
                raise ConfigError(f"task.speed_command.{key} = {value!r} must be a speed >= 0 cm/s.")
        if not (_finite(self.go_prob) and 0.0 <= self.go_prob <= 1.0):
            raise ConfigError(f"task.speed_command.go_prob = {self.go_prob!r} must be a probability in [0, 1].")


TASK_SCHEMAS: Registry[type[TaskConfig]] = Registry("task.name", "task=yaw|waypoints|line", stamp="kind")


@dataclass
class TaskConfig:
    """What every task shares: its name (which class), the termination rule and the targets."""

    name: str = MISSING
    """Which task: yaw, waypoints or line (set by the task group)."""
    threshold_deg: float = 10.0
    """Termination band |theta_e| <= threshold (deg)."""
    terminate_on_target: bool = True
    """End an episode once abs(theta_e) <= threshold_deg (the paper's terminalCondition)."""
    terminate_on_speed: bool = True
    """End an episode once the speed reaches v* (targets.speed; the paper's terminalCondition)."""
    targets: TargetOutputs = field(default_factory=TargetOutputs)

    kind = ""  # the name this schema serves, set by @TASK_SCHEMAS.add

    def __post_init__(self) -> None:
        TASK_SCHEMAS.lookup(self.name)  # an unknown name is refused with the choices
        if self.name != self.kind:
            raise ConfigError(
                f"task.name = {self.name!r} but the task group holds {self.kind!r}; use task={self.name}."
            )
        if not (_finite(self.threshold_deg) and self.threshold_deg >= 0):
            raise ConfigError(f"task.threshold_deg = {self.threshold_deg!r} must be >= 0 deg.")
        for name in ("omega", "alpha", "speed"):
            _require_numbers(f"task.targets.{name}", getattr(self.targets, name))


@TASK_SCHEMAS.add("yaw")
@dataclass
class YawConfig(TaskConfig):
    """Yaw control (Section 6.1)."""

    name: str = "yaw"
    target_deg: float = 0.0
    """theta* (deg), the same for every fish unless `targets_deg` is set."""
    targets_deg: list[float] | None = None
    """Per-fish theta* (deg), cycled over the batch (evaluation grids); None: target_deg for all."""
    init_theta_deg: list[float] | None = None
    """Start headings (deg), cycled over the batch; None samples U[init_range_deg]."""
    init_range_deg: list[float] = field(default_factory=lambda: [-180.0, 180.0])
    """[low, high] (deg) of the start headings drawn when init_theta_deg is None, and of moving targets."""
    retarget_prob: float = 0.0
    """Moving targets (training for path following): after every action step each fish draws a
    new theta* ~ U[init_range_deg] with this probability (mean 1/p steps between changes), from the
    env's seeded generator. 0: the target stays put for the whole episode (the paper)."""
    speed_command: SpeedCommand = field(default_factory=SpeedCommand)
    """Commanded speeds (`SpeedCommand`, off unless `enabled`)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (_finite(self.retarget_prob) and 0.0 <= self.retarget_prob <= 1.0):
            raise ConfigError(
                f"task.retarget_prob = {self.retarget_prob!r} must be a probability in [0, 1] (0: a fixed target)."
            )
        if self.retarget_prob and self.targets_deg:
            raise ConfigError("task.retarget_prob > 0 draws its own targets; leave task.targets_deg unset (null).")
        _require_numbers("task.target_deg", self.target_deg)
        self.speed_command.check()
        if self.speed_command.enabled and self.terminate_on_speed and self.speed_command.hold == 0:
            raise ConfigError(
                "task.speed_command.hold = 0 with task.terminate_on_speed = true ends every hold episode "
                "at its first step (v_total >= v* = 0); set task.terminate_on_speed=false."
            )
        for key in ("targets_deg", "init_theta_deg"):
            if getattr(self, key) is not None:
                _require_numbers(f"task.{key}", getattr(self, key), nonempty=True)
        _require_numbers("task.init_range_deg", self.init_range_deg, length=2)
        if self.init_range_deg[0] > self.init_range_deg[1]:
            raise ConfigError(
                f"task.init_range_deg = {list(self.init_range_deg)} must be [low, high] with low <= high."
            )


@TASK_SCHEMAS.add("waypoints")
@dataclass
class WaypointsConfig(TaskConfig):
    """Waypoint following (Section 6.2, Fig 10A)."""

    name: str = "waypoints"
    waypoints: list[list[float]] = field(
        default_factory=lambda: [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]
    )
    """(x, y) in cm, visited in order."""
    radius: float = 1.0
    """A waypoint counts as reached within this distance (cm)."""
    cyclic: bool = True
    """After the last waypoint, start again from the first."""
    init_pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """x (cm), y (cm), theta (deg)."""
    init_poses: list[list[float]] | None = None
    """Several start poses [x, y, theta (deg)], cycled over the batch (validation); None: init_pose."""
    terminate_on_target: bool = False
    terminate_on_speed: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.waypoints or any(len(w) != 2 for w in self.waypoints):
            raise ConfigError(f"task.waypoints = {self.waypoints} must be a non-empty list of [x, y] in cm.")
        if not self.radius > 0:
            raise ConfigError(f"task.radius = {self.radius} must be > 0 cm.")
        for pose in [self.init_pose, *(self.init_poses or [])]:
            if len(pose) != 3:
                raise ConfigError(f"task start pose {list(pose)} must be [x (cm), y (cm), theta (deg)].")
        _require_numbers("task.waypoints", self.waypoints)
        _require_numbers("task.init_pose", self.init_pose, length=3)
        if self.init_poses is not None:
            _require_poses("task.init_poses", self.init_poses)
        if not _finite(self.radius):
            raise ConfigError(f"task.radius = {self.radius} must be a finite number of cm.")


@TASK_SCHEMAS.add("line")
@dataclass
class LineConfig(TaskConfig):
    """Line following (Section 6.2, Fig 10B, Eq 23)."""

    name: str = "line"
    g: list[float] = field(default_factory=lambda: [0.0, 1.0, 0.0])
    """[g1, g2, g3]: the line g1 x + g2 y + g3 = 0 (default: the x axis, followed towards +x)."""
    gain_deg_per_cm: float = 2.0
    """Eq 23's gain: degrees of heading correction per cm of cross-track error."""
    cte_clip: float = 10.0
    """|CTE| saturation (cm)."""
    correction_sign: float = -1.0
    """Eq 23's sign of the correction (-1 as printed, which converges)."""
    init_poses: list[list[float]] = field(
        default_factory=lambda: [[0.0, 10.0, 0.0], [0.0, -10.0, 0.0], [0.0, 5.0, -90.0], [0.0, -5.0, 135.0]]
    )
    """[x (cm), y (cm), theta (deg)] cycled over the batch."""
    terminate_on_target: bool = False
    terminate_on_speed: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()
        _require_numbers("task.g", self.g, length=3)
        if math.hypot(self.g[0], self.g[1]) == 0:
            raise ConfigError(f"task.g = {self.g} must be [g1, g2, g3] with (g1, g2) != (0, 0).")
        _require_poses("task.init_poses", self.init_poses)
        for key in ("gain_deg_per_cm", "cte_clip", "correction_sign"):
            _require_numbers(f"task.{key}", getattr(self, key))


TASK_NAMES = tuple(TASK_SCHEMAS)  # ("yaw", "waypoints", "line"), in the order they are defined
