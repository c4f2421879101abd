"""Yaw control (Section 6.1): turn to theta* and (optionally) stop there.

Training (SPEC): theta* = 0 and theta(0) ~ U[-pi, pi], everything else at rest; the episode ends as
soon as |theta_e| <= 10 deg or v_total >= v*. Evaluation sets per-fish targets and start headings.
With `retarget_prob` > 0 the target moves: a fish draws a fresh theta* at random action steps, so
one episode holds several turns from a swimming start, as path following asks of the policy.
With `speed_command` each episode is a hold or a go episode, its v* observed (`SpeedCommand`).
"""

from __future__ import annotations

import math

import torch

from fishrl.config import YawConfig
from fishrl.tasks.base import TASKS, Task, heading_deg


@TASKS.add("yaw")
class YawTask(Task):
    reset_options = ("theta", "theta_star")

    @staticmethod
    def config_changes(options: dict) -> dict:
        changes: dict = {}
        if "theta" in options:
            changes["init_theta_deg"] = [heading_deg("theta", options["theta"])]
        if "theta_star" in options:
            changes["target_deg"], changes["targets_deg"] = heading_deg("theta_star", options["theta_star"]), None
        return changes

    def __init__(self, batch_size: int, cfg: YawConfig | None = None) -> None:
        cfg = cfg or YawConfig()
        super().__init__(batch_size, cfg.targets, cfg.threshold_deg, cfg.terminate_on_target, cfg.terminate_on_speed)
        self.cfg = cfg
        if cfg.targets_deg:  # per fish, cycled over the batch (evaluation grids)
            table = torch.deg2rad(torch.tensor(cfg.targets_deg, dtype=torch.float64))
            self.theta_star = table[torch.arange(batch_size) % len(table)]
        else:
            self.theta_star = torch.full((batch_size,), math.radians(cfg.target_deg), dtype=torch.float64)
        self.generator: torch.Generator | None = None  # the env's, kept from reset for moving targets

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        self.generator = generator
        idx = mask.nonzero().flatten()
        n = idx.numel()
        if self.cfg.retarget_prob:  # a new episode starts from the task's own target again
            self.theta_star[mask] = math.radians(self.cfg.target_deg)
        command = self.cfg.speed_command
        if command.enabled:
            go = torch.rand(n, generator=generator, dtype=torch.float64) < command.go_prob
            self.speed_target[idx] = torch.where(go, command.go, command.hold).double()
        if self.cfg.init_theta_deg:
            table = torch.tensor(self.cfg.init_theta_deg, dtype=torch.float64)
            theta = torch.deg2rad(table[idx % len(table)])
        else:
            theta = self._uniform_heading(n)
        return torch.stack([torch.zeros(n, dtype=torch.float64), torch.zeros(n, dtype=torch.float64), theta], -1)

    def target_heading(self, pose: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        """theta*; after an action step (`mask` None) each fish redraws it with `retarget_prob`."""
        p = self.cfg.retarget_prob
        if p and mask is None and self.generator is not None:
            b = self.batch_size
            move = torch.rand(b, generator=self.generator, dtype=torch.float64) < p
            command = self.cfg.speed_command
            if command.enabled and not command.hold_retargets:
                move &= self.speed_target == command.go
            self.theta_star = torch.where(move, self._uniform_heading(b), self.theta_star)
        return self.theta_star

    def _uniform_heading(self, n: int) -> torch.Tensor:
        """`n` headings ~ U[init_range_deg] (rad): start headings and moving targets alike."""
        lo, hi = (math.radians(v) for v in self.cfg.init_range_deg)
        return lo + (hi - lo) * torch.rand(n, generator=self.generator, dtype=torch.float64)
