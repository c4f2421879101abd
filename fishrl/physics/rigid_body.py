"""Planar rigid-body motion with added mass (Eq 8, as printed)."""

from __future__ import annotations

import torch

from fishrl.physics.params import ParamView


def body_derivative(
    theta: torch.Tensor,
    vx: torch.Tensor,
    vy: torch.Tensor,
    omega: torch.Tensor,
    fx: torch.Tensor,
    fy: torch.Tensor,
    tau: torch.Tensor,
    p: ParamView,
) -> tuple[torch.Tensor, ...]:
    """(x_dot, y_dot, theta_dot, vx_dot, vy_dot, omega_dot): kinematics in the inertial frame,
    dynamics in the body frame."""
    cos_t, sin_t = torch.cos(theta), torch.sin(theta)
    mass_x, mass_y = p.M_f + p.M_x, p.M_f + p.M_y
    return (
        vx * cos_t - vy * sin_t,
        vx * sin_t + vy * cos_t,
        omega,
        (mass_y * vy * omega + fx) / mass_x,
        (-mass_x * vx * omega + fy) / mass_y,
        tau / p.J_z,
    )
