"""Line following (Section 6.2, Fig 10B, Eq 23).

Line g1 x + g2 y + g3 = 0; CTE = (g1 x + g2 y + g3) / sqrt(g1^2 + g2^2) (cm);
theta* = atan2(-g1, g2) + sign * 2 deg * clip(CTE, -10, 10) with sign = -1 as printed. The printed
sign converges: a fish on the positive side (CTE > 0) turns towards -n, back to the line
(`tests/test_tasks.py` checks it with a heading controller). `correction_sign` is the knob.
"""

from __future__ import annotations

import math

import torch

from fishrl.config import LineConfig
from fishrl.tasks.base import TASKS, Task, pose_deg


@TASKS.add("line")
class LineTask(Task):
    reset_options = ("pose",)

    @staticmethod
    def config_changes(options: dict) -> dict:
        return {"init_poses": [pose_deg(options["pose"])]} if "pose" in options else {}

    def overlay(self) -> dict:
        return {"waypoints": None, "line": tuple(float(v) for v in self.g)}

    def __init__(self, batch_size: int, cfg: LineConfig | None = None) -> None:
        cfg = cfg or LineConfig()
        super().__init__(batch_size, cfg.targets, cfg.threshold_deg, cfg.terminate_on_target, cfg.terminate_on_speed)
        self.cfg = cfg
        self.g = torch.tensor(cfg.g, dtype=torch.float64)
        self.last_cte = torch.zeros(batch_size, dtype=torch.float64)

    def cross_track_error(self, pose: torch.Tensor) -> torch.Tensor:
        g1, g2, g3 = self.g
        return (g1 * pose[:, 0].double() + g2 * pose[:, 1].double() + g3) / torch.hypot(g1, g2)

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        idx = mask.nonzero().flatten()
        table = torch.tensor(self.cfg.init_poses, dtype=torch.float64)
        pose = table[idx % len(table)].clone()
        pose[:, 2] = torch.deg2rad(pose[:, 2])
        self.last_cte[mask] = self.cross_track_error(pose)
        return pose

    def target_heading(self, pose: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        g1, g2, _ = self.g
        cte = self.cross_track_error(pose)
        self.last_cte = cte
        correction = math.radians(self.cfg.gain_deg_per_cm) * cte.clamp(-self.cfg.cte_clip, self.cfg.cte_clip)
        return torch.atan2(-g1, g2) + self.cfg.correction_sign * correction

    def info(self) -> dict[str, torch.Tensor]:
        return {"cte": self.last_cte.clone()}
