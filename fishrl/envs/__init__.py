"""Environments: the batched TorchRL env and the gymnasium envs (registered on import).

import fishrl.envs, gymnasium as gym
env = gym.make("fishrl/FishYaw-v0", obs="state")
"""

from fishrl.envs.core import EnvConfig, FishCore, ObsConfig
from fishrl.envs.factory import make_core, make_env
from fishrl.envs.gym_env import ENV_IDS, FishGymEnv, register_envs

register_envs()

__all__ = [
    "ENV_IDS",
    "EnvConfig",
    "FishCore",
    "FishGymEnv",
    "ObsConfig",
    "make_core",
    "make_env",
    "register_envs",
]
