"""The LQR-style reward (Eq 22): r = -eta (y_e^T Q y_e + v^T R v).

y = [theta, omega, alpha, v_total], y_e = y* - y with the heading error wrapped to (-pi, pi].
R weighs the four muscle voltages [V1, V2, V3, V4] (SPEC default, `effort_on: voltages`) or the two
inputs [u1, u2] (`effort_on: inputs`, then R has two entries).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

from fishrl.errors import ConfigError

TERMS = ("heading", "yaw_rate", "angle_of_attack", "speed", "effort")
EFFORT_ON = ("voltages", "inputs")


@dataclass
class RewardConfig:
    eta: float = 1.212e-7
    """Scaling factor eta (Table 1)."""
    Q: list[float] = field(default_factory=lambda: [2.0, 0.05, 2000.0, 0.01])
    """diag(Q) over [theta, omega, alpha, v_total]."""
    R: list[float] = field(default_factory=lambda: [0.001, 0.0, 0.001, 0.0])
    """diag(R) over the voltages [V1..V4] (4 entries) or the inputs [u1, u2] (2 entries)."""
    effort_on: str = "voltages"

    def __post_init__(self) -> None:
        if self.effort_on not in EFFORT_ON:
            raise ConfigError(f"reward.effort_on = {self.effort_on!r} is unknown; choose one of {EFFORT_ON}.")
        if len(self.Q) != 4:
            raise ConfigError(
                f"reward.Q has {len(self.Q)} entries {list(self.Q)}; it needs 4: [theta, omega, alpha, v_total]."
            )
        want = 4 if self.effort_on == "voltages" else 2
        if len(self.R) != want:
            raise ConfigError(
                f"reward.R has {len(self.R)} entries {list(self.R)} but reward.effort_on = {self.effort_on!r} "
                f"needs {want} ([V1, V2, V3, V4] or [u1, u2]); e.g. reward=paper_inputs."
            )
        if any(q < 0 for q in [*self.Q, *self.R]) or not self.eta > 0:
            raise ConfigError(f"reward: eta = {self.eta} must be > 0 and Q = {list(self.Q)}, R = {list(self.R)} >= 0.")


class LQRReward:
    """Eq 22, batched; returns the total and each term (their sum is the total)."""

    def __init__(self, cfg: RewardConfig | None = None) -> None:
        self.cfg = cfg or RewardConfig()
        self.q = torch.tensor(self.cfg.Q, dtype=torch.float64)
        self.r = torch.tensor(self.cfg.R, dtype=torch.float64)

    def __call__(
        self,
        heading_error: torch.Tensor,
        omega_error: torch.Tensor,
        alpha_error: torch.Tensor,
        speed_error: torch.Tensor,
        volts: torch.Tensor,
        inputs: torch.Tensor,
    ) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        """Errors are y* - y per output `(B,)`; volts `(B, 4)` and inputs `(B, 2)` in V."""
        eta = self.cfg.eta
        effort_vec = volts if self.cfg.effort_on == "voltages" else inputs
        terms = {
            "heading": -eta * self.q[0] * heading_error.double() ** 2,
            "yaw_rate": -eta * self.q[1] * omega_error.double() ** 2,
            "angle_of_attack": -eta * self.q[2] * alpha_error.double() ** 2,
            "speed": -eta * self.q[3] * speed_error.double() ** 2,
            "effort": -eta * (effort_vec.double() ** 2 * self.r).sum(-1),
        }
        total = sum(terms.values())
        return total, terms
