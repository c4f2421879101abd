"""Yaw control (Section 6.1): turn to theta* and (optionally) stop there.

Training (SPEC): theta* = 0 and theta(0) ~ U[-pi, pi], everything else at rest; the episode ends as
soon as |theta_e| <= 10 deg or v_total >= v*. Evaluation sets per-fish targets and start headings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch

from fishrl.tasks.base import TargetOutputs, Task


@dataclass
class YawConfig:
    target_deg: float = 0.0
    """theta* (deg), the same for every fish unless `set_targets` overrides it."""
    init_theta_deg: list[float] | None = None
    """Start headings (deg), cycled over the batch; None samples U[init_range_deg]."""
    init_range_deg: list[float] = field(default_factory=lambda: [-180.0, 180.0])
    threshold_deg: float = 10.0
    """Termination band |theta_e| <= threshold (deg)."""
    terminate_on_target: bool = True
    """The paper's rule; false makes the reward do the holding (experiment fast_yaw_hold)."""
    terminate_on_speed: bool = True
    targets: TargetOutputs = field(default_factory=TargetOutputs)


class YawTask(Task):
    name = "yaw"

    def __init__(self, batch_size: int, cfg: YawConfig | None = None) -> None:
        cfg = cfg or YawConfig()
        super().__init__(batch_size, cfg.targets, cfg.threshold_deg, cfg.terminate_on_target, cfg.terminate_on_speed)
        self.cfg = cfg
        self.theta_star = torch.full((batch_size,), math.radians(cfg.target_deg), dtype=torch.float64)

    def set_targets(self, theta_star_rad: torch.Tensor) -> None:
        """Per-fish targets (evaluation grids)."""
        self.theta_star = torch.as_tensor(theta_star_rad, dtype=torch.float64).expand(self.batch_size).clone()

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        idx = mask.nonzero().flatten()
        n = idx.numel()
        if self.cfg.init_theta_deg:
            table = torch.tensor(self.cfg.init_theta_deg, dtype=torch.float64)
            theta = torch.deg2rad(table[idx % len(table)])
        else:
            lo, hi = (math.radians(v) for v in self.cfg.init_range_deg)
            theta = lo + (hi - lo) * torch.rand(n, generator=generator, dtype=torch.float64)
        return torch.stack([torch.zeros(n, dtype=torch.float64), torch.zeros(n, dtype=torch.float64), theta], -1)

    def target_heading(self, pose: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        return self.theta_star
