"""Build envs from typed configs (`fishrl.config`); a plain mapping is accepted for each group
(gymnasium kwargs, notebooks) and checked as a composed config is."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import torch

from fishrl.config import (
    EnvConfig,
    FishParams,
    ObsConfig,
    RewardConfig,
    SimConfig,
    TaskConfig,
    check_fish_drawn,
    from_mapping,
)
from fishrl.envs.core import FishCore
from fishrl.reward import LQRReward
from fishrl.tasks import make_task

Group = Mapping[str, Any] | None


def as_config(cls: type, value: Any, group: str) -> Any:
    """`value` if it already is a `cls`, else a `cls` built from the mapping (None: defaults)."""
    return value if isinstance(value, cls) else from_mapping(cls, value, group)


def make_core(
    fish: FishParams | torch.Tensor | Group = None,
    sim: SimConfig | Group = None,
    task: TaskConfig | Group = None,
    reward: RewardConfig | Group = None,
    obs: ObsConfig | Group = None,
    env: EnvConfig | Group = None,
) -> FishCore:
    """The batched env logic; `fish` may also be a `(B, P)` per-fish parameter table."""
    batching: EnvConfig = as_config(EnvConfig, env, "env")
    fish = fish if isinstance(fish, torch.Tensor) else as_config(FishParams, fish, "fish")
    seen: ObsConfig = as_config(ObsConfig, obs, "obs")
    if seen.images and isinstance(fish, FishParams):  # a checkpoint's images, or a notebook's
        check_fish_drawn(seen.render, fish.l1, fish.l2, fish.l3)
    return FishCore(
        task=make_task(task, batching.num_envs),
        reward=LQRReward(as_config(RewardConfig, reward, "reward")),
        fish=fish,
        sim=as_config(SimConfig, sim, "sim"),
        obs=seen,
        env=batching,
    )


def make_env(fish=None, sim=None, task=None, reward=None, obs=None, env=None):
    """The batched TorchRL env (`fishrl.envs.torchrl_env.FishEnv`)."""
    from fishrl.envs.torchrl_env import FishEnv

    return FishEnv(make_core(fish, sim, task, reward, obs, env))
