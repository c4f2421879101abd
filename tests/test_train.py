"""Training pipeline: every config composes and instantiates, the debug run, resume, determinism."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
import torch
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import open_dict

from fishrl.agents import CheckpointError, load_policy
from fishrl.agents.ddpg import AgentConfig, make_ddpg_agent
from fishrl.config import build
from fishrl.tracking import LoggerConfig
from fishrl.train import BufferConfig, CollectorConfig, make_train_env, train

CONF = Path(__file__).resolve().parents[1] / "conf"
GROUPS = ["fish", "sim", "task", "reward", "obs", "env", "agent", "collector", "buffer", "logger"]
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))


def train_cfg(*overrides: str, run_dir: Path | None = None):
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("train", overrides=list(overrides))
    if run_dir is not None:
        with open_dict(cfg):
            cfg.run_dir = str(run_dir)
    return cfg


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


def instantiate_parts(cfg) -> None:
    env = make_train_env(cfg)
    agent = make_ddpg_agent(env, build(AgentConfig, cfg.agent, "agent"))
    build(CollectorConfig, cfg.collector, "collector")
    build(BufferConfig, cfg.buffer, "buffer")
    build(LoggerConfig, cfg.logger, "logger")
    td = env.reset()
    assert agent.actor(td)["action"].shape == (env.batch_size[0], 2)


@pytest.mark.parametrize(("group", "option"), [(g, o) for g in GROUPS for o in options(g)])
def test_every_group_option_composes_and_instantiates(group, option):
    cfg = train_cfg(f"{group}={option}", "env.num_envs=2")
    instantiate_parts(cfg)


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_composes_and_instantiates(experiment):
    cfg = train_cfg(f"experiment={experiment}")
    assert cfg.name
    with open_dict(cfg):
        cfg.env.num_envs = min(cfg.env.num_envs, 2)
    instantiate_parts(cfg)


def test_experiment_headers_give_their_command():
    for name in EXPERIMENTS:
        text = (CONF / "experiment" / f"{name}.yaml").read_text()
        assert text.startswith("# @package _global_") and f"experiment={name}" in text


def test_debug_run_writes_its_artefacts(tmp_path):
    final = train(train_cfg("experiment=debug"), tmp_path)
    assert final["frames"] == 96 and final["updates"] > 50
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    for key in ("loss/actor", "loss/critic", "train/episode_reward", "reward/heading", "time/fps"):
        assert key in metrics and metrics[key].notna().any(), key
    assert torch.isfinite(torch.tensor(metrics[["loss/actor", "loss/critic"]].dropna().to_numpy())).all()
    for name in (
        "config.yaml",
        "command.txt",
        "learning_curve.png",
        "final_metrics.json",
        "checkpoints/policy.pt",
        "checkpoints/training_state.pt",
    ):
        assert (tmp_path / name).exists(), name
    # the policy loads without Hydra and acts within the bounds
    actor, spec, meta = load_policy(tmp_path / "checkpoints" / "policy.pt")
    assert spec.obs_mode == "pixels" and meta["frames"] == 96
    env = make_train_env(train_cfg("experiment=debug"))
    action = actor(env.reset())["action"]
    assert action.shape == (2, 2) and action.abs().max() <= 25.0


def test_killed_and_resumed_run_ends_like_a_straight_one(tmp_path):
    straight = train(train_cfg("experiment=debug"), tmp_path / "straight")
    first = train(train_cfg("experiment=debug", "collector.total_frames=48"), tmp_path / "resumed")
    assert first["frames"] == 48
    resumed = train(train_cfg("experiment=debug", f"resume={tmp_path / 'resumed'}"), tmp_path / "resumed")
    assert resumed["frames"] == straight["frames"] == 96
    a = pd.read_csv(tmp_path / "straight" / "metrics.csv")
    b = pd.read_csv(tmp_path / "resumed" / "metrics.csv")
    assert set(a.columns) == set(b.columns)
    assert b.frames.tolist() == sorted(set(b.frames)) and b.frames.iloc[-1] == 96  # no repeated rows


def test_same_seed_same_first_losses(tmp_path):
    a = train(train_cfg("experiment=debug", "collector.total_frames=48"), tmp_path / "a")
    b = train(train_cfg("experiment=debug", "collector.total_frames=48"), tmp_path / "b")
    la = pd.read_csv(tmp_path / "a" / "metrics.csv")[["loss/actor", "loss/critic"]].dropna()
    lb = pd.read_csv(tmp_path / "b" / "metrics.csv")[["loss/actor", "loss/critic"]].dropna()
    assert len(la) >= 2 and la.to_numpy().tolist() == lb.to_numpy().tolist()
    c = train(train_cfg("experiment=debug", "collector.total_frames=48", "seed=1"), tmp_path / "c")
    lc = pd.read_csv(tmp_path / "c" / "metrics.csv")[["loss/actor", "loss/critic"]].dropna()
    assert la.to_numpy().tolist() != lc.to_numpy().tolist()
    assert a["frames"] == b["frames"] == c["frames"]


def test_resume_refuses_another_model_config(tmp_path):
    train(train_cfg("experiment=debug", "collector.total_frames=32"), tmp_path)
    with pytest.raises(CheckpointError, match="another model/obs config"):
        train(train_cfg("experiment=debug", "obs=state", f"resume={tmp_path}"), tmp_path / "other")
    with pytest.raises(CheckpointError, match="cannot resume from .*no training_state.pt at"):
        train(train_cfg("experiment=debug", f"resume={tmp_path / 'nowhere'}"), tmp_path / "x")


def test_final_metrics_json(tmp_path):
    train(train_cfg("experiment=debug", "collector.total_frames=32", "logger=none"), tmp_path)
    final = json.loads((tmp_path / "final_metrics.json").read_text())
    assert final["frames"] == 32 and "loss/critic" in final


@pytest.mark.parametrize(
    ("backend", "package"), [("tensorboard", "tensorboard"), ("mlflow", "mlflow"), ("wandb", "wandb")]
)
def test_tracking_backends(tmp_path, backend, package, monkeypatch):
    pytest.importorskip(package)
    monkeypatch.setenv("WANDB_MODE", "offline")
    monkeypatch.setenv("WANDB_DIR", str(tmp_path))
    train(train_cfg("experiment=debug", "collector.total_frames=32", f"logger={backend}"), tmp_path)
    written = {p.name for p in tmp_path.rglob("*")}
    expected = {"tensorboard": "tensorboard", "mlflow": "mlflow.db", "wandb": "wandb"}[backend]
    assert any(expected in name for name in written), sorted(written)[:20]


def test_compiled_target_update_matches_softupdate():
    """fast_yaw compiles SoftUpdate.step; it must move the targets exactly as the eager one does."""
    cfg = train_cfg("experiment=fast_yaw", "env.num_envs=2")
    agent = make_ddpg_agent(make_train_env(cfg), build(AgentConfig, cfg.agent, "agent"))
    with torch.no_grad():
        for p in agent.loss.actor_network_params.values(True, True):
            p.add_(1.0)
    snapshot = {k: v.clone() for k, v in agent.loss.state_dict().items()}
    before = agent.loss.target_actor_network_params.clone()
    agent.target_updater.step()
    eager = agent.loss.target_actor_network_params.clone()
    agent.loss.load_state_dict(snapshot)
    torch.compile(agent.target_updater.step)()
    compiled = agent.loss.target_actor_network_params

    def largest(td):
        return max(v.abs().max().item() for v in td.values(True, True))

    assert largest(eager - before) == pytest.approx(cfg.agent.tau, rel=1e-3)  # tau x the +1 step
    assert largest(eager - compiled) < 1e-6
