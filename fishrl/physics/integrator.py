"""Fixed-step integrators over a batch, with the input held constant over the step (ZOH)."""

from __future__ import annotations

from collections.abc import Callable

import torch

Derivative = Callable[[torch.Tensor], torch.Tensor]


def euler_step(f: Derivative, state: torch.Tensor, dt: float) -> torch.Tensor:
    return state + dt * f(state)


def rk4_step(f: Derivative, state: torch.Tensor, dt: float) -> torch.Tensor:
    """Classical 4th-order Runge-Kutta."""
    k1 = f(state)
    k2 = f(state + (0.5 * dt) * k1)
    k3 = f(state + (0.5 * dt) * k2)
    k4 = f(state + dt * k3)
    return state + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


STEPPERS: dict[str, Callable[[Derivative, torch.Tensor, float], torch.Tensor]] = {
    "rk4": rk4_step,
    "euler": euler_step,
}
