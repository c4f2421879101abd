"""Build envs from config groups; each factory takes only its own group."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fishrl.config import build, to_plain
from fishrl.envs.core import EnvConfig, FishCore, ObsConfig
from fishrl.physics import FishParams, SimConfig
from fishrl.reward import LQRReward, RewardConfig
from fishrl.tasks import make_task


def make_fish(cfg: Mapping[str, Any] | None) -> FishParams:
    return FishParams.from_config(to_plain(cfg))


def make_sim(cfg: Mapping[str, Any] | None) -> SimConfig:
    return SimConfig.from_config(to_plain(cfg))


def make_reward(cfg: Mapping[str, Any] | None) -> LQRReward:
    return LQRReward(build(RewardConfig, cfg, "reward", ignore=("name",)))


def make_obs(cfg: Mapping[str, Any] | None) -> ObsConfig:
    return build(ObsConfig, cfg, "obs", ignore=("name",))


def make_env_config(cfg: Mapping[str, Any] | None) -> EnvConfig:
    return build(EnvConfig, cfg, "env")


def make_core(fish=None, sim=None, task=None, reward=None, obs=None, env=None) -> FishCore:
    env_cfg = make_env_config(env)
    return FishCore(
        task=make_task(task, env_cfg.num_envs),
        reward=make_reward(reward),
        fish=make_fish(fish),
        sim=make_sim(sim),
        obs=make_obs(obs),
        env=env_cfg,
    )


def make_env(fish=None, sim=None, task=None, reward=None, obs=None, env=None):
    """The batched TorchRL env (`fishrl.envs.torchrl_env.FishEnv`)."""
    from fishrl.envs.torchrl_env import FishEnv

    return FishEnv(make_core(fish, sim, task, reward, obs, env))
