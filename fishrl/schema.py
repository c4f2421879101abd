"""Validate a whole composed config before any work starts (every group against its dataclass).

`validate_train(cfg)` and `validate_eval(cfg)` build every group's typed dataclass: a misspelt key,
a wrong type, a Q or R of the wrong length, a negative mass or time step, or an unknown task stops
here with a `ConfigError` that names the key, the bad value and what is allowed.
"""

from __future__ import annotations

import inspect

from omegaconf import DictConfig

from fishrl.config import build, to_plain
from fishrl.errors import ConfigError, unknown_key_message

TRAIN_KEYS = {
    "fish",
    "sim",
    "task",
    "reward",
    "obs",
    "env",
    "agent",
    "collector",
    "buffer",
    "logger",
    "checkpoint",
    "validation",
    "name",
    "seed",
    "torch_threads",
    "skip_completed",
    "progress_bar",
    "resume",
    "run_dir",
}
EVAL_KEYS = {
    "eval",
    "fish",
    "sim",
    "controller",
    "policy",
    "label",
    "obs_mode",
    "out_dir",
    "torch_threads",
    "skip_completed",
}


def _top_level(cfg: DictConfig, allowed: set[str], app: str) -> None:
    for key in cfg:
        if key not in allowed and key != "hydra":
            raise ConfigError(unknown_key_message(app, str(key), allowed))


def validate_env_groups(cfg: DictConfig) -> None:
    from fishrl.envs.core import EnvConfig, ObsConfig
    from fishrl.physics import FishParams, SimConfig
    from fishrl.reward import RewardConfig
    from fishrl.tasks import task_config

    FishParams.from_config(to_plain(cfg.fish))
    SimConfig.from_config(to_plain(cfg.sim))
    if "task" in cfg:
        task_config(cfg.task)
    if "reward" in cfg:
        build(RewardConfig, cfg.reward, "reward", ignore=("name",))
    if "obs" in cfg:  # train's obs group (fishrl-eval's checkpoint brings its own)
        build(ObsConfig, cfg.obs, "obs", ignore=("name",))
    if "env" in cfg:
        build(EnvConfig, cfg.env, "env")


def validate_train(cfg: DictConfig) -> None:
    from fishrl.agents.ddpg import AgentConfig
    from fishrl.tracking import LoggerConfig
    from fishrl.train import BufferConfig, CheckpointConfig, CollectorConfig, ValidationConfig

    _top_level(cfg, TRAIN_KEYS, "train")
    validate_env_groups(cfg)
    build(AgentConfig, cfg.agent, "agent")
    collector = build(CollectorConfig, cfg.collector, "collector")
    build(BufferConfig, cfg.buffer, "buffer")
    build(LoggerConfig, cfg.logger, "logger")
    build(CheckpointConfig, cfg.checkpoint, "checkpoint")
    build(ValidationConfig, cfg.get("validation"), "validation")
    for key in ("seed", "torch_threads"):
        if not isinstance(cfg[key], int) or isinstance(cfg[key], bool) or (key == "torch_threads" and cfg[key] < 1):
            raise ConfigError(f"{key} = {cfg[key]!r} must be an integer{' >= 1' if key == 'torch_threads' else ''}.")
    collector.check_fits(int(cfg.env.num_envs))


def validate_eval(cfg: DictConfig) -> None:
    from fishrl.controllers import StrokeHeadingController
    from fishrl.evaluate import SUITES

    _top_level(cfg, EVAL_KEYS, "evaluate")
    validate_env_groups(cfg)
    suite_cfg = dict(to_plain(cfg.eval))
    suite = suite_cfg.pop("suite", None)
    if suite not in SUITES:
        raise ConfigError(f"eval.suite = {suite!r} is unknown; choose one of {sorted(SUITES)} (eval=yaw_grid|...).")
    params = inspect.signature(SUITES[suite]).parameters
    allowed = {p for p in params if p not in ("policy", "obs_mode", "fish", "sim")}
    for key, value in suite_cfg.items():
        if key not in allowed:
            raise ConfigError(unknown_key_message("eval", key, allowed))
        default = params[key].default
        if isinstance(default, float) and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise ConfigError(f"eval.{key} = {value!r} must be a number.")
        if key == "duration_s" and not value > 0:
            raise ConfigError(f"eval.duration_s = {value} must be > 0 seconds.")
    if cfg.policy == "baseline":
        build(StrokeHeadingController, cfg.controller, "controller")
    if cfg.obs_mode is not None and cfg.obs_mode not in ("pixels", "state"):
        raise ConfigError(f"obs_mode = {cfg.obs_mode!r} is unknown; choose pixels or state.")
