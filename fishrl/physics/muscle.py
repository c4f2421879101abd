"""SCP muscles: thermo-electrical heating and thermo-mechanical contraction (Eqs 4-7).

Two antagonistic pairs, (m1, m2) at joint j1 and (m3, m4) at joint j2. Each pair has one
mechanical state: the contraction a of m1 (so dL2 = -a) and b of m3 (dL4 = -b). Each muscle heats
from its own voltage (SPEC: the paper's u1^2 for both muscles of a pair would cancel).
"""

from __future__ import annotations

import torch

from fishrl.physics.params import ParamView


def muscle_voltages(u: torch.Tensor, v_max: torch.Tensor) -> torch.Tensor:
    """`(B, 2)` inputs -> `(B, 4)` muscle voltages [V1, V2, V3, V4], after clipping to +-V_max.

    u1 = -V1 + V2 and u2 = -V3 + V4 with V1 V2 = V3 V4 = 0.
    """
    v_max = v_max.unsqueeze(-1)
    u = torch.minimum(torch.maximum(u, -v_max), v_max)
    neg, pos = torch.clamp(-u, min=0), torch.clamp(u, min=0)
    return torch.stack([neg[:, 0], pos[:, 0], neg[:, 1], pos[:, 1]], dim=-1)


def inputs_from_voltages(volts: torch.Tensor) -> torch.Tensor:
    """`(B, 4)` muscle voltages -> `(B, 2)` inputs [u1, u2] = [-V1 + V2, -V3 + V4] (the clipped action)."""
    return torch.stack([volts[:, 1] - volts[:, 0], volts[:, 3] - volts[:, 2]], -1)


def heating_voltages(volts: torch.Tensor, reading: str = "per_muscle") -> torch.Tensor:
    """Voltages that heat each muscle: its own (SPEC) or, read literally, |u_pair| for both."""
    if reading == "per_muscle":
        return volts
    pair = volts[:, 0::2] + volts[:, 1::2]  # |u1|, |u2|
    return pair.repeat_interleave(2, dim=-1)


def heating_rate(dT: torch.Tensor, volts: torch.Tensor, p: ParamView) -> torch.Tensor:
    """Eq 6 per muscle: d(dT_i)/dt = (V_i^2 - lambda R_m dT_i) / (C_th R_m); `(B, 4)`."""
    lam, r, c = p.lam.unsqueeze(-1), p.R_m.unsqueeze(-1), p.C_th.unsqueeze(-1)
    return (volts * volts - lam * r * dT) / (c * r)


def pair_acceleration(
    dT_pos: torch.Tensor,
    dT_neg: torch.Tensor,
    contraction: torch.Tensor,
    rate: torch.Tensor,
    p: ParamView,
) -> torch.Tensor:
    """Eqs 5, 7 for one pair: (F_pos - F_neg) / M_m, where the pos muscle contracts by `contraction`.

    F_i = c_m dT_i - k_m dL_i - b_m dL_i_dot with dL_pos = contraction, dL_neg = -contraction.
    """
    f_pos = p.c_m * dT_pos - p.k_m * contraction - p.b_m * rate
    f_neg = p.c_m * dT_neg + p.k_m * contraction + p.b_m * rate
    return (f_pos - f_neg) / p.M_m
