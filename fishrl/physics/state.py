"""Layout of the 14-number state of one fish (SPEC "State of one fish").

A batch of fish is a `(B, 14)` tensor; columns are named here so no code indexes by magic number.
"""

from __future__ import annotations

from typing import NamedTuple

import torch

STATE_FIELDS: tuple[str, ...] = (
    "x",  # cm, inertial frame
    "y",  # cm
    "theta",  # rad, heading (not wrapped: the integral of omega)
    "vx",  # cm/s, surge (body frame)
    "vy",  # cm/s, sway (body frame)
    "omega",  # rad/s, yaw rate
    "dL1",  # cm, contraction a of muscle m1 (dL2 = -a)
    "dL1_dot",  # cm/s
    "dL3",  # cm, contraction b of muscle m3 (dL4 = -b)
    "dL3_dot",  # cm/s
    "dT1",  # degC above ambient, muscle m1
    "dT2",
    "dT3",
    "dT4",
)
STATE_DIM = len(STATE_FIELDS)
IDX = {name: i for i, name in enumerate(STATE_FIELDS)}
POSE = slice(IDX["x"], IDX["theta"] + 1)
BODY_VELOCITY = slice(IDX["vx"], IDX["omega"] + 1)
TEMPERATURES = slice(IDX["dT1"], IDX["dT4"] + 1)


class FishState(NamedTuple):
    """Named `(B,)` columns of a `(B, 14)` state tensor."""

    x: torch.Tensor
    y: torch.Tensor
    theta: torch.Tensor
    vx: torch.Tensor
    vy: torch.Tensor
    omega: torch.Tensor
    a: torch.Tensor
    a_dot: torch.Tensor
    b: torch.Tensor
    b_dot: torch.Tensor
    dT1: torch.Tensor
    dT2: torch.Tensor
    dT3: torch.Tensor
    dT4: torch.Tensor


def unpack(state: torch.Tensor) -> FishState:
    return FishState(*state.unbind(-1))


def rest_state(
    batch_size: int,
    dtype: torch.dtype = torch.float32,
    x: torch.Tensor | float = 0.0,
    y: torch.Tensor | float = 0.0,
    theta: torch.Tensor | float = 0.0,
) -> torch.Tensor:
    """Fish at rest (muscles relaxed and at ambient temperature) at the given poses."""
    state = torch.zeros(batch_size, STATE_DIM, dtype=dtype)
    state[:, IDX["x"]] = torch.as_tensor(x, dtype=dtype)
    state[:, IDX["y"]] = torch.as_tensor(y, dtype=dtype)
    state[:, IDX["theta"]] = torch.as_tensor(theta, dtype=dtype)
    return state
