"""A hand-written heading controller: the reference any learned policy should beat.

The tail flaps as a square wave of `amplitude` volts and period `period_steps` action steps (forward
thrust), biased by a PD law on the heading error, bias = kp theta_e - kd omega (turning: thrust is
~psi_dot^2, so its torque has the sign of the tail angle, and a biased stroke turns the fish).
The derivative term matters most: with J_z = 0.0035 g cm^2 and quadratic yaw damping only, a fish
that arrives with any yaw rate keeps spinning. Gains were picked by a batched grid search over
targets 30, 90, 180 and -120 deg (`docs/reproduction.md`).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from fishrl.config import StrokeControllerConfig


@dataclass
class StrokeHeadingController(StrokeControllerConfig):
    """The controller: its gains (`StrokeControllerConfig`) and the stroke phase."""

    def __post_init__(self) -> None:
        self.t = 0

    def reset(self) -> None:
        self.t = 0

    def __call__(self, observation: torch.Tensor) -> torch.Tensor:
        """`(B, n)` observation vectors -> `(B, 2)` actions [u1 = 0, u2] in V."""
        obs = observation.double()
        phase = 1.0 if (self.t // max(1, self.period_steps // 2)) % 2 == 0 else -1.0
        self.t += 1
        bias = self.kp * obs[:, self.theta_error_index] - self.kd * obs[:, self.omega_index]
        u2 = (bias + self.amplitude * phase).clamp(-self.v_max, self.v_max)
        return torch.stack([torch.zeros_like(u2), u2], -1).to(observation.dtype)
