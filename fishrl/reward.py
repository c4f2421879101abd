"""The LQR-style reward (Eq 22): r = -eta (y_e^T Q y_e + v^T R v).

y = [theta, omega, alpha, v_total], y_e = y* - y with the heading error wrapped to (-pi, pi].
R weighs the four muscle voltages [V1, V2, V3, V4] (SPEC default, `effort_on: voltages`) or the two
inputs [u1, u2] (`effort_on: inputs`, then R has two entries). `heading_abs` > 0 adds
-eta * heading_abs * abs(theta_e) to the heading term, and `hold_bonus` > 0 adds +eta * hold_bonus
while abs(theta_e) < hold_deg and the commanded speed is at most `hold_bonus_max_speed` (both beyond
the paper; 0 by default).
"""

from __future__ import annotations

import functools
import math
import operator

import torch

from fishrl.config import RewardConfig

TERMS = ("heading", "yaw_rate", "angle_of_attack", "speed", "effort")


class LQRReward:
    """Eq 22, batched; returns the total and each term (their sum is the total)."""

    def __init__(self, cfg: RewardConfig | None = None) -> None:
        self.cfg = cfg or RewardConfig()
        self.q = torch.tensor(self.cfg.Q, dtype=torch.float64)
        self.r = torch.tensor(self.cfg.R, dtype=torch.float64)
        self.hold_band = math.radians(self.cfg.hold_deg)  # rad: where `hold_bonus` pays

    def __call__(
        self,
        heading_error: torch.Tensor,
        omega_error: torch.Tensor,
        alpha_error: torch.Tensor,
        speed_error: torch.Tensor,
        volts: torch.Tensor,
        inputs: torch.Tensor,
        speed_target: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        """Errors are y* - y per output `(B,)`; volts `(B, 4)` and inputs `(B, 2)` in V;
        `speed_target` the commanded v* `(B,)` (cm/s), read only by `hold_bonus_max_speed`."""
        cfg, eta = self.cfg, self.cfg.eta
        error = heading_error.double()
        effort_vec = volts if cfg.effort_on == "voltages" else inputs
        in_band = error.abs() < self.hold_band
        if cfg.hold_bonus_max_speed < math.inf:  # without v* the bonus would pay everywhere, unasked
            if speed_target is None:
                raise ValueError("reward.hold_bonus_max_speed is set: pass speed_target, the commanded v* (cm/s)")
            in_band &= speed_target <= cfg.hold_bonus_max_speed
        terms = {
            "heading": -eta * (self.q[0] * error**2 + cfg.heading_abs * error.abs())
            + eta * cfg.hold_bonus * in_band.double(),
            "yaw_rate": -eta * self.q[1] * omega_error.double() ** 2,
            "angle_of_attack": -eta * self.q[2] * alpha_error.double() ** 2,
            "speed": -eta * self.q[3] * speed_error.double() ** 2,
            "effort": -eta * (effort_vec.double() ** 2 * self.r).sum(-1),
        }
        total = functools.reduce(operator.add, terms.values())  # sum()'s order, without its int start
        return total, terms
