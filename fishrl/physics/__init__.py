"""The paper's fish model (Eqs 1-18): pure batched tensor math, no RL imports."""

from fishrl.physics.params import PARAM_NAMES, FishParams, SimConfig, stack_params
from fishrl.physics.simulator import FishSimulator
from fishrl.physics.state import STATE_FIELDS, rest_state, unpack

__all__ = [
    "PARAM_NAMES",
    "STATE_FIELDS",
    "FishParams",
    "FishSimulator",
    "SimConfig",
    "rest_state",
    "stack_params",
    "unpack",
]
