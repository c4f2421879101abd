"""Waypoint following (Section 6.2, Fig 10A): steer at the current waypoint, switch within 1 cm.

theta* = atan2(y_w - y, x_w - x) every action step. Default waypoints: the corners of a square
about the origin with 32 cm sides (a little over 2 body lengths, BL = 15 cm), visited cyclically.
"""

from __future__ import annotations

import torch

from fishrl.config import WaypointsConfig
from fishrl.tasks.base import TASKS, Task, pose_deg


@TASKS.add("waypoints")
class WaypointsTask(Task):
    reset_options = ("pose",)

    @staticmethod
    def config_changes(options: dict) -> dict:
        return {"init_pose": pose_deg(options["pose"])} if "pose" in options else {}

    def overlay(self) -> dict:
        return {"waypoints": self.points.numpy(), "line": None}

    def __init__(self, batch_size: int, cfg: WaypointsConfig | None = None) -> None:
        cfg = cfg or WaypointsConfig()
        super().__init__(batch_size, cfg.targets, cfg.threshold_deg, cfg.terminate_on_target, cfg.terminate_on_speed)
        self.cfg = cfg
        self.points = torch.tensor(cfg.waypoints, dtype=torch.float64)
        self.current = torch.zeros(batch_size, dtype=torch.long)
        self.reached = torch.zeros(batch_size, dtype=torch.long)

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        self.current[mask] = 0
        self.reached[mask] = 0
        table = torch.tensor(self.cfg.init_poses or [self.cfg.init_pose], dtype=torch.float64)
        pose = table[mask.nonzero().flatten() % len(table)]
        pose[:, 2] = torch.deg2rad(pose[:, 2])
        return pose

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
