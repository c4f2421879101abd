"""What the peers share with fishrl's own run: the hold preset's env and reward, and its test.

`hold_env()` is `fishrl/FishYaw-v0` with `experiment=hold_fast`'s fish, physics, task, reward (the
hold band's bonus among it) and 60 s episodes, its actions rescaled to +-1 and its rewards scaled
by the preset's `agent.reward_scale` (1e5; fishrl scales them inside its loss): what an
off-the-shelf agent expects. `test_grid()` is `fishrl-eval eval=yaw_grid` (36 targets, 60 s) on a
policy of such an agent, scored by the hold targets fishrl's own runs are held to.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch

REPO = Path(__file__).resolve().parents[2]


@functools.cache
def hold_config():
    """`experiment=hold_fast` (fishrl's side of the race) as fishrl-train composes it (the typed
    config), also from inside another Hydra app (TorchRL's script): its global Hydra is set aside
    while this one composes."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.initialize import get_gh_backup, restore_gh_from_backup

    from fishrl.config import typed

    outer = get_gh_backup()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(str(REPO / "conf"), version_base=None):
            return typed(compose("train", overrides=["experiment=hold_fast"]), "train")
    finally:
        restore_gh_from_backup(outer)


def hold_env():
    """The hold preset's gymnasium env, actions on +-1, rewards x `agent.reward_scale`."""
    import gymnasium as gym

    import fishrl.envs  # noqa: F401  (registers the envs)

    cfg = hold_config()
    task = {k: v for k, v in dataclasses.asdict(cfg.task).items() if k != "name"}
    env = gym.make(
        "fishrl/FishYaw-v0",
        obs="state",
        task=task,
        fish=dataclasses.asdict(cfg.fish),
        sim=dataclasses.asdict(cfg.sim),
        reward=dataclasses.asdict(cfg.reward),
        t_total=cfg.env.t_total,
    )
    env = gym.wrappers.RescaleAction(env, np.float32(-1.0), np.float32(1.0))
    scale = float(cfg.agent.reward_scale)
    return gym.wrappers.TransformReward(env, lambda r: scale * r)


def test_grid(act: Callable[[np.ndarray], np.ndarray]) -> dict[str, float]:
    """The test grid (`fishrl-eval eval=yaw_grid`) of `act`, a map from a batch of observations to
    actions on +-1; its summary and whether it meets the hold targets (`targets_met`)."""
    from fishrl.eval.metrics import targets_met, yaw_grid_summary
    from fishrl.eval.suites import yaw_grid

    v_max = float(hold_config().fish.V_max)

    def policy(td):
        with torch.no_grad():
            return torch.as_tensor(act(td["observation"].numpy()), dtype=torch.float32) * v_max

    table, _ = yaw_grid(policy, obs_mode="state", duration_s=60.0)
    summary = yaw_grid_summary(table)
    return {**summary, "targets_met": float(targets_met(summary, len(table)))}


def write_result(path: str | Path, **result) -> None:
    """One peer's result as JSON (what benchmarks/report.py reads back)."""
    Path(path).write_text(json.dumps(result, indent=2, default=float) + "\n")
    print(json.dumps(result, default=float), file=sys.stderr)
