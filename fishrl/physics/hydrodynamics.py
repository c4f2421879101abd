"""Hydrodynamic forces and moment on the body (Eqs 9-16), in the body frame."""

from __future__ import annotations

import torch

from fishrl.physics.params import ParamView


def angle_of_attack(vx: torch.Tensor, vy: torch.Tensor, reading: str = "atan2") -> torch.Tensor:
    """alpha = atan2(vy, vx) (0 at rest): atan2, not atan, so drag opposes motion in any direction.

    reading='atan' is the paper's literal tan^-1(v_y / v_x) in (-pi/2, pi/2) (sign(vy) pi/2 at
    v_x = 0, 0 at rest), kept as an ablation.
    """
    if reading == "atan2":
        return torch.atan2(vy, vx)
    safe = torch.where(vx == 0, torch.ones_like(vx), vx)
    return torch.where(vx == 0, torch.sign(vy) * (torch.pi / 2), torch.atan(vy / safe))


def body_forces(
    vx: torch.Tensor,
    vy: torch.Tensor,
    omega: torch.Tensor,
    psi1: torch.Tensor,
    psi2: torch.Tensor,
    psi1_dot: torch.Tensor,
    psi2_dot: torch.Tensor,
    p: ParamView,
    reading: str = "atan2",
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """(F_x, F_y, tau_z): thrust of both flapping links, drag, lift and quadratic yaw damping."""
    speed_sq = vx * vx + vy * vy
    alpha = angle_of_attack(vx, vy, reading)
    drag = (p.K_D + p.K_Da * alpha * alpha) * speed_sq
    lift = p.K_L * alpha * speed_sq
    yaw_damping = -p.K_M * omega * omega.abs()
    thrust1 = p.K_j1 * p.l1 * psi1_dot * psi1_dot
    thrust2 = p.K_j2 * p.l3 * psi2_dot * psi2_dot
    cos_a, sin_a = torch.cos(alpha), torch.sin(alpha)
    sin1, sin2 = torch.sin(psi1), torch.sin(psi2)
    fx = -thrust1 * torch.cos(psi1) + thrust2 * torch.cos(psi2) - drag * cos_a + lift * sin_a
    fy = thrust1 * sin1 + thrust2 * sin2 - drag * sin_a - lift * cos_a
    tau = yaw_damping + thrust1 * p.K_M1 * sin1 + thrust2 * p.K_M2 * sin2
    return fx, fy, tau
