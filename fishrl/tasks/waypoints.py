"""Waypoint following (Section 6.2, Fig 10A): steer at the current waypoint, switch within 1 cm.

theta* = atan2(y_w - y, x_w - x) every action step. Default waypoints: the corners of a square
about the origin with 32 cm sides (a little over 2 body lengths, BL = 15 cm), visited cyclically.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

from fishrl.errors import ConfigError
from fishrl.tasks.base import TargetOutputs, Task


@dataclass
class WaypointsConfig:
    waypoints: list[list[float]] = field(
        default_factory=lambda: [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]
    )
    """(x, y) in cm, visited in order."""
    radius: float = 1.0
    """A waypoint counts as reached within this distance (cm)."""
    cyclic: bool = True
    init_pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """x (cm), y (cm), theta (deg)."""
    threshold_deg: float = 10.0
    terminate_on_target: bool = False
    terminate_on_speed: bool = False
    targets: TargetOutputs = field(default_factory=TargetOutputs)


class WaypointsTask(Task):
    name = "waypoints"

    def __init__(self, batch_size: int, cfg: WaypointsConfig | None = None) -> None:
        cfg = cfg or WaypointsConfig()
        super().__init__(batch_size, cfg.targets, cfg.threshold_deg, cfg.terminate_on_target, cfg.terminate_on_speed)
        if not cfg.waypoints or any(len(w) != 2 for w in cfg.waypoints):
            raise ConfigError(f"task.waypoints = {cfg.waypoints} must be a non-empty list of [x, y] in cm.")
        if not cfg.radius > 0:
            raise ConfigError(f"task.radius = {cfg.radius} must be > 0 cm.")
        self.cfg = cfg
        self.points = torch.tensor(cfg.waypoints, dtype=torch.float64)
        self.current = torch.zeros(batch_size, dtype=torch.long)
        self.reached = torch.zeros(batch_size, dtype=torch.long)

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        self.current[mask] = 0
        self.reached[mask] = 0
        x, y, theta_deg = self.cfg.init_pose
        pose = torch.tensor([x, y, torch.pi * theta_deg / 180.0], dtype=torch.float64)
        return pose.expand(int(mask.sum()), 3).clone()

    def target_heading(self, pose: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        """Switch every fish (in `mask`) within `radius` of its waypoint to the next one, then aim at it."""
        pose = pose.double()
        n = len(self.points)
        close = (self.points[self.current] - pose[:, :2]).norm(dim=-1) < self.cfg.radius
        if mask is not None:
            close &= mask
        self.reached += close.long()
        nxt = self.current + close.long()
        self.current = torch.remainder(nxt, n) if self.cfg.cyclic else torch.clamp(nxt, max=n - 1)
        delta = self.points[self.current] - pose[:, :2]
        return torch.atan2(delta[:, 1], delta[:, 0])

    def info(self) -> dict[str, torch.Tensor]:
        return {"waypoint": self.current.double(), "waypoints_reached": self.reached.double()}
