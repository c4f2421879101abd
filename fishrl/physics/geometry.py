"""3-link geometry: joint angles from muscle contractions and their rates (Eqs 1-3, 17-18).

In each pair the contracted muscle is the active one, of length L = L0 - |contraction| with
L0 = |l_i| + |l_j|. The law of cosines gives |psi| = arccos((L^2 - l_i^2 - l_j^2) / (2 l_i l_j)).
Near psi = 0 this is computed as |psi| = 2 asin(sqrt((1 - c) / 2)) with
1 - c = |d| (2 L0 - |d|) / (2 l_i l_j): the same function, without float32 cancellation.
"""

from __future__ import annotations

import torch

from fishrl.physics.params import ParamView


def _joint(
    contraction: torch.Tensor,
    rate: torch.Tensor,
    l_a: torch.Tensor,
    l_b: torch.Tensor,
    eps: torch.Tensor,
) -> tuple[torch.Tensor, torch.Tensor]:
    """|psi| and d|psi|/dt of one joint (both `(B,)`), with the SPEC's regularized derivative."""
    mag = contraction.abs()
    rest = l_a + l_b
    length = rest - mag
    one_minus_c = torch.clamp(mag * (2 * rest - mag) / (2 * l_a * l_b), 0.0, 2.0)
    abs_psi = 2 * torch.asin(torch.sqrt(0.5 * one_minus_c))
    sin_sq = one_minus_c * (2 - one_minus_c)  # 1 - c^2
    abs_rate = length * torch.sign(contraction) * rate / (l_a * l_b * torch.sqrt(sin_sq + eps * eps))
    return abs_psi, abs_rate


def joint_kinematics(
    a: torch.Tensor,
    a_dot: torch.Tensor,
    b: torch.Tensor,
    b_dot: torch.Tensor,
    p: ParamView,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """(psi1, psi2, psi1_dot, psi2_dot) in rad and rad/s.

    psi1 > 0 when m1 is contracted (a > 0); psi2 < 0 when m3 is contracted (b > 0), so a positive
    u2 (which heats m4) gives a positive tail angle.
    """
    abs1, rate1 = _joint(a, a_dot, p.l1, p.l2, p.psi_dot_eps)
    abs2, rate2 = _joint(b, b_dot, p.l2, p.l3, p.psi_dot_eps)
    sign1, sign2 = torch.sign(a), -torch.sign(b)
    return sign1 * abs1, sign2 * abs2, sign1 * rate1, sign2 * rate2
