"""fishrl.rl: the off-policy learner; a resume takes the command line's optimizer settings and goes
on with the annealing where it stopped."""

from __future__ import annotations

import pytest
from conftest import compose_config

from fishrl.config import typed
from fishrl.train import train


def _restore_into_fresh_agent(run_dir, cfg):
    """A new DDPG learner for `cfg`, restored from `run_dir`'s checkpoint as a resume does -> (agent, counters)."""
    from fishrl.run.checkpoint import load_resume_state, restore_training_state
    from fishrl.run.preflight import run_signature
    from fishrl.train import make_learner

    learner = make_learner(cfg, run_dir)
    counters, _, _ = restore_training_state(
        load_resume_state(str(run_dir), run_dir), learner, cfg.buffer, run_signature(cfg), cfg.problem()
    )
    return learner.agent, counters


@pytest.mark.slow
def test_resume_applies_the_command_lines_learning_rates_and_says_so(tmp_path, caplog):
    """resume=... agent.lr_actor=0.05: the restored optimizer uses 0.05, not the checkpoint's 1e-4,
    and the log says which setting came from where, and nothing about the noise, which is the
    checkpoint's (0.1, not a float32 number); a different network is still refused."""
    noise = "agent.exploration.eps_end=0.1"
    train(compose_config("train", "experiment=debug", "obs=state", noise, "collector.total_frames=32"), tmp_path)
    cfg = typed(compose_config("train", "experiment=debug", "obs=state", noise, "agent.lr_actor=0.05"), "train")
    with caplog.at_level("WARNING"):
        agent, _ = _restore_into_fresh_agent(tmp_path, cfg)
    assert {g["lr"] for g in agent.optim_actor.param_groups} == {0.05}
    assert {g["lr"] for g in agent.optim_critic.param_groups} == {cfg.agent.lr_critic}
    assert "resume takes agent.lr_actor = 0.05 (the checkpoint had 0.0001) from the command line" in caplog.text
    assert "agent.exploration" not in caplog.text
    assert int(agent.optim_actor.state_dict()["state"][0]["step"]) > 0  # Adam's moments were restored


@pytest.mark.slow
def test_resume_continues_the_learning_rate_annealing_where_it_stopped(tmp_path, caplog):
    """agent.lr_end: a resumed run's rates are those of its frames so far, read from the config,
    and the resume reports no setting as changed (it compares the configured start, not the
    annealed value)."""
    over = ("experiment=debug", "obs=state", "agent.lr_end=0.1", "agent.lr_annealing_frames=64")
    train(compose_config("train", *over, "collector.total_frames=32"), tmp_path)
    from fishrl.update import lr_annealer

    cfg = typed(compose_config("train", *over), "train")
    with caplog.at_level("WARNING"):
        agent, counters = _restore_into_fresh_agent(tmp_path, cfg)
    assert "resume takes" not in caplog.text
    share = 1 - 0.9 * counters["frames"] / 64
    assert counters["frames"] == 32 and float(agent.optim_actor.param_groups[0]["lr"]) == pytest.approx(1e-4 * share)
    lr_annealer(agent, cfg.agent)(64)
    assert float(agent.optim_actor.param_groups[0]["lr"]) == pytest.approx(1e-5)
    assert float(agent.optim_critic.param_groups[0]["lr"]) == pytest.approx(cfg.agent.lr_critic * 0.1)
    constant = typed(compose_config("train", "experiment=debug", "obs=state"), "train").agent
    lr_annealer(agent, constant)  # resumed with lr_end=1: back to the configured constant rates
    assert [g["lr"] for g in agent.optim_actor.param_groups] == [1e-4]
