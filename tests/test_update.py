"""fishrl.update: one gradient update, and what it refuses."""

from __future__ import annotations

import pytest
from conftest import compose_config

from fishrl.agents.ddpg import make_ddpg_agent
from fishrl.collect import make_train_env
from fishrl.config import typed
from fishrl.update import make_update, update


def test_the_learner_refuses_nan_losses_and_says_where_from():
    cfg = typed(compose_config("train", "experiment=debug", "obs=state"), "train")
    env = make_train_env(**cfg.env_groups())
    agent = make_ddpg_agent(env, cfg.agent)
    td = env.rollout(4, break_when_any_done=False).reshape(-1)
    good = td.select(
        "observation",
        "state",
        "action",
        ("next", "observation"),
        ("next", "state"),
        ("next", "reward"),
        ("next", "done"),
        ("next", "terminated"),
    )
    step = make_update(agent, 1.0)
    update(step, good.clone())  # a healthy batch passes
    bad = good.clone()
    bad["next", "reward"][0] = float("nan")
    with pytest.raises(FloatingPointError, match=r"loss/critic is nan.*all finite: False"):
        update(step, bad)
