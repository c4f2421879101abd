"""The full model as one ODE: state derivative of a batch of fish (the eager reference).

Composes the muscle (Eqs 4-7), geometry (Eqs 1-3, 17-18), hydrodynamics (Eqs 9-16) and rigid-body
(Eq 8) modules. The fused kernel in `fishrl.physics.kernel` computes the same function and is
tested against this one.
"""

from __future__ import annotations

from typing import NamedTuple

import torch

from fishrl.physics import geometry, hydrodynamics, muscle, rigid_body
from fishrl.physics.params import ParamView
from fishrl.physics.state import TEMPERATURES, unpack


def state_derivative(
    state: torch.Tensor,
    volts: torch.Tensor,
    p: ParamView,
    angle_of_attack: str = "atan2",
    heating: str = "per_muscle",
) -> torch.Tensor:
    """d(state)/dt for `(B, 14)` states under `(B, 4)` muscle voltages.

    `angle_of_attack` and `heating` select the reading of the paper (`SimConfig`).
    """
    s = unpack(state)
    heat = muscle.heating_voltages(volts, heating)
    dT_dot = muscle.heating_rate(state[:, TEMPERATURES], heat, p)
    a_ddot = muscle.pair_acceleration(s.dT1, s.dT2, s.a, s.a_dot, p)
    b_ddot = muscle.pair_acceleration(s.dT3, s.dT4, s.b, s.b_dot, p)
    psi1, psi2, psi1_dot, psi2_dot = geometry.joint_kinematics(s.a, s.a_dot, s.b, s.b_dot, p)
    fx, fy, tau = hydrodynamics.body_forces(s.vx, s.vy, s.omega, psi1, psi2, psi1_dot, psi2_dot, p, angle_of_attack)
    body = rigid_body.body_derivative(s.theta, s.vx, s.vy, s.omega, fx, fy, tau, p)
    muscles = torch.stack([s.a_dot, a_ddot, s.b_dot, b_ddot], dim=-1)
    return torch.cat([torch.stack(body, dim=-1), muscles, dT_dot], dim=-1)


class Outputs(NamedTuple):
    """Derived quantities of a state, each `(B,)`: what the observation, reward and plots use."""

    psi1: torch.Tensor
    psi2: torch.Tensor
    psi1_dot: torch.Tensor
    psi2_dot: torch.Tensor
    alpha: torch.Tensor
    speed: torch.Tensor


def outputs(state: torch.Tensor, p: ParamView, angle_of_attack: str = "atan2") -> Outputs:
    s = unpack(state)
    psi1, psi2, psi1_dot, psi2_dot = geometry.joint_kinematics(s.a, s.a_dot, s.b, s.b_dot, p)
    alpha = hydrodynamics.angle_of_attack(s.vx, s.vy, angle_of_attack)
    speed = torch.sqrt(s.vx * s.vx + s.vy * s.vy)
    return Outputs(psi1, psi2, psi1_dot, psi2_dot, alpha, speed)
