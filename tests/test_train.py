"""Training pipeline: every config composes and instantiates, the debug run, resume, determinism."""

from __future__ import annotations

import copy
import json
import os
import signal
import sys
import time
from pathlib import Path

import forkcli
import pandas as pd
import pytest
import torch
import torch._inductor.config  # noqa: F401 - the fallback_random patch below
from conftest import compose_config
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import open_dict

from fishrl.agents import CheckpointError, load_policy, make_agent
from fishrl.agents.ddpg import make_ddpg_agent
from fishrl.agents.networks import ActorNet
from fishrl.cli import check_before_run
from fishrl.collect import make_collector, make_train_env, policy_weight_sync, transition_keys
from fishrl.config import ActorConfig, TrainConfig, typed
from fishrl.errors import ConfigError
from fishrl.eval.metrics import validation_score, yaw_grid_summary
from fishrl.eval.policies import actor_policy
from fishrl.eval.suites import yaw_grid
from fishrl.eval_cli import run_eval
from fishrl.replay import make_replay_buffer
from fishrl.train import train
from fishrl.update import lr_annealer, make_update

CONF = Path(__file__).resolve().parents[1] / "conf"
GROUPS = ["fish", "sim", "task", "reward", "obs", "env", "agent", "collector", "buffer", "logger"]
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))


def train_cfg(*overrides: str):
    return compose_config("train", *overrides)


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


def instantiate_parts(cfg) -> None:
    cfg = typed(cfg, "train")
    assert isinstance(cfg, TrainConfig)
    env = make_train_env(**cfg.env_groups())
    agent = make_ddpg_agent(env, cfg.agent)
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


@pytest.mark.slow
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
    env = make_train_env(**typed(train_cfg("experiment=debug"), "train").env_groups())
    action = actor(env.reset())["action"]
    assert action.shape == (2, 2) and action.abs().max() <= 25.0


@pytest.mark.slow
def test_a_policy_trained_with_the_temperatures_is_evaluated_with_them_and_refused_without(tmp_path):
    from fishrl.errors import ConfigError
    from fishrl.eval_cli import run_eval

    cfg = train_cfg("experiment=debug", "obs=state", "obs.temperatures=true", "collector.total_frames=32")
    train(cfg, tmp_path)
    _, spec, _ = load_policy(tmp_path / "checkpoints" / "policy.pt")
    assert (spec.obs_mode, spec.vector_dim) == ("state+temperatures", 15)
    assert json.loads((tmp_path / "card.json").read_text())["obs"] == "state+temperatures"
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        over = [f"policy={tmp_path}", "eval=yaw_grid", "eval.step_deg=90", "eval.duration_s=5"]
        ok, wrong = compose("evaluate", overrides=over), compose("evaluate", overrides=[*over, "obs_mode=state"])
    run_eval(ok, tmp_path / "eval")  # builds the env with the temperatures: the vector fits the actor
    assert len(pd.read_csv(tmp_path / "eval" / "yaw_grid.csv")) == 4
    with pytest.raises(ConfigError, match="trained with obs=state\\+temperatures"):
        run_eval(wrong, tmp_path / "wrong")


@pytest.mark.slow
def test_the_policy_a_run_ends_with_is_validated_too(tmp_path, monkeypatch):
    """56 frames, a validation every 24: at 24 and 48 as the interval says, and at 56, the end, so
    the last policy is among those policy_best.pt is chosen from."""
    import fishrl.train as train_module

    at: list[int] = []
    monkeypatch.setattr(train_module, "validate_policy", lambda *_: at.append(0) or {"mean_abs_error_deg": -len(at)})
    over = ("experiment=debug", "obs=state", "collector.total_frames=56", "validation.interval_frames=24")
    final = train(train_cfg(*over, "validation.keep_each=true"), tmp_path)
    assert len(at) == 3 and final["validation_best"]["frames"] == 56  # the last one scored best here
    kept = sorted(p.name for p in (tmp_path / "checkpoints" / "validated").iterdir())
    assert kept == ["policy_000000024.pt", "policy_000000048.pt", "policy_000000056.pt"]


@pytest.mark.parametrize(
    "over, said",
    [
        (("agent.batch_size=900", "buffer.size=1000"), "agent.batch_size = 900 is more than the 96 transitions"),
        (("collector.total_frames=8",), "collector.init_random_frames = 16 is more than the run's 8 frames"),
        (("agent.batch_size=100", "buffer.size=100", "collector.total_frames=200"), None),  # 100 held: it updates
    ],
)
def test_a_run_that_could_never_update_is_refused_before_it_starts(over, said):
    """agent.batch_size=900 buffer.size=1000 with 96 frames ended "complete" with 0 updates."""
    if said is None:
        typed(train_cfg("experiment=debug", *over), "train")
        return
    with pytest.raises(ConfigError, match=rf"{said} .*no update would ever run"):
        typed(train_cfg("experiment=debug", *over), "train")


def test_a_stop_signal_ends_a_validation_at_once_and_the_run_checkpoints(tmp_path, monkeypatch):
    """validation.interval_frames=16 validation.duration_s=1e12 stayed in validation and logged
    SIGTERM without acting on it: the duration is bounded as eval.duration_s is, and a signal
    during a validation (here one that would never end) abandons it and stops the run."""
    import time

    import fishrl.train as train_module

    with pytest.raises(ConfigError, match=r"validation.duration_s = 1e\+12 must be <= 86400 s"):
        typed(train_cfg("experiment=debug", "validation.interval_frames=16", "validation.duration_s=1e12"), "train")

    def endless(*_) -> dict:
        os.kill(os.getpid(), signal.SIGTERM)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            time.sleep(0.01)
        raise AssertionError("the stop signal did not end the validation")

    monkeypatch.setattr(train_module, "validate_policy", endless)
    over = ("experiment=debug", "obs=state", "collector.total_frames=4000", "validation.interval_frames=16")
    final = train(train_cfg(*over), tmp_path)
    assert final["stopped_early"] and final["frames"] < 4000 and "validation_best" not in final
    state = torch.load(tmp_path / "checkpoints" / "training_state.pt", weights_only=True)
    assert state["counters"]["frames"] == final["frames"]  # checkpointed where it stopped


@pytest.mark.slow
@pytest.mark.parametrize(("score", "kept"), [("mean_abs_error", 0), ("hold", 1)])
def test_policy_best_is_chosen_by_the_configured_score(tmp_path, monkeypatch, score, kept):
    """Three validations, the first best over the whole run and the second over the last 30 s:
    `validation.score` decides which one becomes policy_best.pt."""
    import fishrl.train as train_module

    summaries = iter(
        [
            {"mean_abs_error_deg": 5.0, "mean_last_abs_max_deg": 12.0},
            {"mean_abs_error_deg": 8.0, "mean_last_abs_max_deg": 3.0},
            {"mean_abs_error_deg": 9.0, "mean_last_abs_max_deg": 20.0},
        ]
    )
    seen: list[dict] = []

    def validate(*_) -> dict:
        seen.append(next(summaries))
        return seen[-1]

    monkeypatch.setattr(train_module, "validate_policy", validate)
    over = ("experiment=debug", "obs=state", "collector.total_frames=48", "validation.interval_frames=16")
    final = train(train_cfg(*over, f"validation.score={score}", "validation.keep_each=true"), tmp_path)
    assert len(seen) == 3
    assert {k: v for k, v in final["validation_best"].items() if k != "frames"} == seen[kept]
    kept_each = sorted((tmp_path / "checkpoints" / "validated").glob("policy_*.pt"))  # every one, best or not
    assert [load_policy(p)[2]["validation"] for p in kept_each] == seen
    assert [load_policy(p)[2]["frames"] for p in kept_each] == [16, 32, 48]


@pytest.mark.slow
def test_the_card_records_when_a_validation_first_met_the_targets(tmp_path, monkeypatch):
    """card.json's `time_to_target`: the frames and wall seconds of the first validation that met
    the hold targets (the second here, not the third that met them again), kept across a resume;
    a run whose validations never met them has none."""
    import fishrl.train as train_module

    met = {"settled": 36.0, "sse_within_5deg": 36.0, "held_5deg_last": 34.0, "median_swing_deg": 9.0, "targets": 36.0}
    summaries = iter([{**met, "held_5deg_last": 33.0}, met, met, met])

    def validate(*_) -> dict:
        return {"mean_abs_error_deg": 5.0, "mean_last_abs_max_deg": 3.0, **next(summaries)}

    monkeypatch.setattr(train_module, "validate_policy", validate)
    over = ("experiment=debug", "obs=state", "validation.interval_frames=16")
    first = train(train_cfg(*over, "collector.total_frames=48"), tmp_path)
    assert first["time_to_target"]["frames"] == 32 and 0 < first["time_to_target"]["wall_s"] < first["wall_s"]
    final = train(train_cfg(*over, "collector.total_frames=64", f"resume={tmp_path}"), tmp_path)
    card = json.loads((tmp_path / "card.json").read_text())
    assert card["time_to_target"] == final["time_to_target"] == first["time_to_target"]
    assert "cores" in card["host"]  # the machine the seconds were measured on
    monkeypatch.setattr(train_module, "validate_policy", lambda *_: {"mean_abs_error_deg": 5.0, **met, "settled": 35.0})
    never = train(train_cfg(*over, "collector.total_frames=32"), tmp_path / "never")
    assert "time_to_target" not in never
    assert json.loads((tmp_path / "never" / "card.json").read_text())["time_to_target"] is None


@pytest.mark.slow
def test_validation_logs_eval_metrics_and_keeps_the_best_policy(tmp_path):
    """validation.interval_frames: eval/* metrics, policy_best.pt = the best-scoring validation
    (re-validating the saved weights gives the same numbers), remembered across a resume."""
    over = ("experiment=debug", "obs=state", "validation.interval_frames=16", "validation.duration_s=10")
    first = train(train_cfg(*over, "collector.total_frames=48"), tmp_path)
    final = train(train_cfg(*over, f"resume={tmp_path}"), tmp_path)
    evals = pd.read_csv(tmp_path / "metrics.csv").dropna(subset=["eval/settled"])
    assert len(evals) >= 4 and {"eval/mean_abs_error_deg", "eval/median_swing_deg", "time/eval"} <= set(evals.columns)
    rows = [{k.removeprefix("eval/"): v for k, v in r.items()} for r in evals.to_dict("records")]
    best = final["validation_best"]
    assert validation_score(best) == max(validation_score(r) for r in rows)
    assert validation_score(best) >= validation_score(first["validation_best"])
    actor, _, meta = load_policy(tmp_path / "checkpoints" / "policy_best.pt")
    assert meta["validation"] == best and meta["frames"] == best["frames"]
    table, _ = yaw_grid(actor_policy(actor), duration_s=10.0, offset_deg=5.0)
    again = {**yaw_grid_summary(table), "targets": float(len(table))}
    assert again == pytest.approx({k: v for k, v in best.items() if k != "frames"}, nan_ok=True)


@pytest.mark.slow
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


@pytest.mark.slow
def test_a_resumed_runs_wall_time_counts_every_sitting(tmp_path):
    """card.json's wall_s is the training time of all sittings: the checkpoint carries the time so
    far (here set to 1000 s by hand), and the resumed sitting adds its own."""

    first = train(train_cfg("experiment=debug", "collector.total_frames=48", "buffer.checkpoint=false"), tmp_path)
    path = tmp_path / "checkpoints" / "training_state.pt"
    state = torch.load(path, weights_only=False)
    checkpointed_s = state["loop"]["wall_s"]
    assert 0 < checkpointed_s <= first["wall_s"]
    state["loop"]["wall_s"] = 1000.0
    torch.save(state, path)
    t = time.perf_counter()
    resumed = train(train_cfg("experiment=debug", "resume=auto"), tmp_path)
    assert 1000.0 < resumed["wall_s"] < 1000.0 + (time.perf_counter() - t)
    card = json.loads((tmp_path / "card.json").read_text())
    assert card["wall_s"] == round(resumed["wall_s"], 1)
    # and the card says how it was run: one record per sitting, from the checkpoint and this process
    first_sitting, second = card["sittings"]
    assert (first_sitting["frames_at_start"], first_sitting["frames_at_end"]) == (0, 48)
    assert (second["frames_at_start"], second["frames_at_end"]) == (48, resumed["frames"])
    assert first_sitting["buffer_rows_at_start"] == 0 and second["buffer_rows_at_start"] == 0  # none was saved
    # the first sitting as its last checkpoint recorded it, to the second (unrounded)
    assert first_sitting["wall_s"] == checkpointed_s and second["wall_s_before"] == 1000.0
    assert 0 < second["wall_s"] < time.perf_counter() - t and second["commit"] == card["commit"]
    assert card["device"] == first_sitting["device"] == second["device"] == "cpu"
    again = train(train_cfg("experiment=debug", "resume=auto", "collector.total_frames=160"), tmp_path)
    third = again["sittings"][-1]
    assert len(again["sittings"]) == 3 and third["frames_at_start"] == resumed["frames"]
    assert third["buffer_rows_at_start"] == resumed["frames"] - 48  # what the second sitting collected, saved


@pytest.mark.slow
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


@pytest.mark.slow
def test_resume_refuses_another_model_config(tmp_path):
    train(train_cfg("experiment=debug", "collector.total_frames=32"), tmp_path)
    with pytest.raises(CheckpointError, match="another model/obs config"):
        train(train_cfg("experiment=debug", "obs=state", f"resume={tmp_path}"), tmp_path / "other")
    with pytest.raises(CheckpointError, match="cannot resume from .*no training_state.pt at"):
        train(train_cfg("experiment=debug", f"resume={tmp_path / 'nowhere'}"), tmp_path / "x")


def test_resume_signature_names_the_algorithm_the_n_steps_and_the_learner():
    """A checkpoint resumes only into the algorithm, the n-step rows and the learner that wrote it."""
    from fishrl.run.preflight import run_signature

    sig = {
        a: run_signature(typed(train_cfg("experiment=debug", f"agent={a}"), "train")) for a in ("ddpg", "td3", "sac")
    }
    assert set(sig["ddpg"]) == {"obs", "actor", "critic", "algorithm", "n_steps", "learner"}
    assert [sig[a]["algorithm"] for a in sig] == ["ddpg", "td3", "sac"] and sig["ddpg"]["learner"] == "rl"
    assert sig["td3"] != sig["sac"] != sig["ddpg"]
    three = run_signature(typed(train_cfg("experiment=debug", "agent.n_steps=3"), "train"))
    assert three["n_steps"] == 3 and three != sig["ddpg"]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("overrides", "saved"), [((), True), (("buffer.checkpoint=false",), False), (("buffer=memmap",), False)]
)
def test_resume_checkpoints_hold_the_buffer_only_when_asked_and_in_memory(tmp_path, overrides, saved):
    """buffer.checkpoint=false saves none, and a memmap buffer is on disk already: no copy of it."""
    from fishrl.run.checkpoint import STATE_FILE, STATE_FORMAT, buffer_file, safe_load

    train(train_cfg("experiment=debug", "collector.total_frames=32", "logger=none", *overrides), tmp_path)
    files = sorted(p.name for p in (tmp_path / "checkpoints").glob("buffer-*.pt"))
    named = safe_load(tmp_path / "checkpoints" / STATE_FILE, STATE_FORMAT)["buffer_file"]
    assert (files, named) == (([buffer_file(32)], buffer_file(32)) if saved else ([], ""))


def test_resume_seed_everything_seeds_python_numpy_and_torch_from_the_seed():
    """Each seed its own streams in all three generators; numpy takes the seed mod 2**32 (its limit)."""
    import random

    import numpy as np

    from fishrl.run.checkpoint import seed_everything

    def draws(seed):
        seed_everything(seed)
        return random.random(), float(np.random.random()), float(torch.rand(()))

    one, two = draws(1), draws(2)
    assert all(a != b for a, b in zip(one, two))
    assert draws(1) == one and draws(2**32 + 1)[1] == one[1]


def test_resume_keeps_each_gpus_generator(monkeypatch, tmp_path):
    """With device=cuda the exploration noise is drawn on the GPU, so a checkpoint holds each GPU's
    generator (a tensor, so `weights_only` loads it) and a resume restores as many as it has GPUs.
    No GPU here: torch.cuda's generator calls are stood in for."""
    from fishrl.agents.checkpoint import atomic_save
    from fishrl.run.checkpoint import rng_state, set_rng_state

    gpus = [torch.arange(16, dtype=torch.uint8), torch.arange(16, 32, dtype=torch.uint8)]
    restored: list[list[torch.Tensor]] = []
    monkeypatch.setattr(torch.cuda, "is_initialized", lambda: True)
    monkeypatch.setattr(torch.cuda, "get_rng_state_all", lambda: gpus)
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    monkeypatch.setattr(torch.cuda, "device_count", lambda: 1)  # resumed on a machine with one GPU
    monkeypatch.setattr(torch.cuda, "set_rng_state_all", restored.append)
    atomic_save({"rng": rng_state()}, tmp_path / "state.pt")
    state = torch.load(tmp_path / "state.pt", weights_only=True)["rng"]
    set_rng_state(state)
    assert len(restored) == 1 and len(restored[0]) == 1 and torch.equal(restored[0][0], gpus[0])

    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)  # resumed on a CPU: nothing to restore
    set_rng_state(state)
    assert len(restored) == 1


@pytest.mark.slow
def test_final_metrics_json(tmp_path):
    train(train_cfg("experiment=debug", "collector.total_frames=32", "logger=none"), tmp_path)
    final = json.loads((tmp_path / "final_metrics.json").read_text())
    assert final["frames"] == 32 and "loss/critic" in final


@pytest.mark.parametrize(
    ("backend", "package"), [("tensorboard", "tensorboard"), ("mlflow", "mlflow"), ("wandb", "wandb")]
)
@pytest.mark.slow
def test_tracking_backends(tmp_path, backend, package, monkeypatch):
    pytest.importorskip(package)
    monkeypatch.setenv("WANDB_MODE", "offline")
    monkeypatch.setenv("WANDB_DIR", str(tmp_path))
    monkeypatch.chdir(tmp_path)  # MLflow's default store is outputs/mlflow.db under the working directory
    train(train_cfg("experiment=debug", "collector.total_frames=32", f"logger={backend}"), tmp_path / "run")
    written = {p.name for p in tmp_path.rglob("*")}
    expected = {"tensorboard": "tensorboard", "mlflow": "mlflow.db", "wandb": "wandb"}[backend]
    assert any(expected in name for name in written), sorted(written)[:20]


def _textbook_cnn(net, pixels):
    """The actor's CNN as first written: nn.Conv2d -> nn.ReLU -> nn.MaxPool2d -> nn.Flatten on the
    whole image (ActorNet.features crops, pools before the ReLU, and pools through a custom op)."""
    return net.cnn((pixels.float() / 255.0).contiguous(memory_format=torch.channels_last))


def test_actor_cnn_features_equal_the_textbook_cnn_values_and_gradients():
    torch.manual_seed(0)
    net = ActorNet(6, 128, ActorConfig(), 1.0)
    env = make_train_env(**typed(train_cfg("experiment=debug", "obs=pixels", "env.num_envs=8"), "train").env_groups())
    rendered = env.rollout(4, break_when_any_done=False)["pixels"].reshape(-1, 1, 128, 128)  # flat: many ties
    noise = torch.randint(0, 256, (8, 1, 128, 128), dtype=torch.uint8)
    for pixels in (rendered, noise):
        ref, ours = _textbook_cnn(net, pixels), net.features(pixels)
        assert torch.equal(ref, ours)
        g = torch.randn_like(ref)
        for a, b in zip(
            torch.autograd.grad(ref, list(net.cnn.parameters()), g),
            torch.autograd.grad(ours, list(net.cnn.parameters()), g),
        ):
            torch.testing.assert_close(b, a, rtol=1e-5, atol=1e-6)


def test_the_collector_acts_with_the_updated_weights_with_or_without_a_copy():
    """The weight sync is skipped only when the collector holds the optimizer's own tensors."""
    cfg = typed(train_cfg("experiment=debug", "env.num_envs=2"), "train")
    env = make_train_env(**cfg.env_groups())
    agent = make_ddpg_agent(env, cfg.agent)
    td = env.reset()

    def acts_alike(collector) -> bool:
        return torch.equal(collector.policy(td.clone())["action"], agent.exploration_policy(td.clone())["action"])

    shared = make_collector(cfg.collector, env, agent.exploration_policy, 0)
    copied = make_collector(cfg.collector, env, copy.deepcopy(agent.exploration_policy), 0)  # as on another device
    syncs = [policy_weight_sync(c, agent.exploration_policy) for c in (shared, copied)]
    agent.noise.eps.fill_(0.0)  # compare the actor, not the noise
    with torch.no_grad():
        for p in agent.exploration_policy.parameters():
            p.add_(0.1)
    assert acts_alike(shared) and not acts_alike(copied)
    for sync in syncs:
        sync()
    assert acts_alike(shared) and acts_alike(copied)


@pytest.mark.parametrize("storage", ["memory", "memmap"])
def test_the_buffer_draws_what_torchrls_storage_draws(tmp_path, storage, monkeypatch):
    """Drawing by rows (`index_select`, which a sampled batch does take) gives TorchRL's own draw of
    the same indices, key for key, while the buffer fills and after it wraps; other indices still
    go through TorchRL's own path."""
    from torchrl.data import LazyMemmapStorage, LazyTensorStorage

    rows_copied = []
    index_select = torch.index_select
    monkeypatch.setattr(torch, "index_select", lambda *a: rows_copied.append(1) or index_select(*a))

    cfg = typed(
        train_cfg(
            "experiment=debug",
            "obs=pixels",
            "obs.size=16",
            "obs.rho=0.9",  # the whole fish in 16 px
            f"buffer={storage}",
            "buffer.size=12",
            "agent.batch_size=4",
            "env.num_envs=1",
        ),
        "train",
    )
    ours = make_replay_buffer(cfg.buffer, tmp_path)._storage
    theirs = LazyMemmapStorage(12, scratch_dir=tmp_path / "theirs") if storage == "memmap" else LazyTensorStorage(12)
    assert type(ours) is not type(theirs)
    env = make_train_env(**cfg.env_groups())
    written = 0
    for fill in (7, 9):  # 7 of 12, then 16: wrapped
        data = env.rollout(fill, break_when_any_done=False).reshape(-1)
        for s in (ours, theirs):
            s.set(torch.arange(written, written + fill) % 12, data)
        written += fill
        idx = torch.randint(0, len(ours), (10,))
        drawn, expected = ours.get(idx), theirs.get(idx)
        assert rows_copied, "a sampled batch should be gathered by index_select"
        rows_copied.clear()
        assert drawn.batch_size == expected.batch_size == torch.Size([10])
        assert set(drawn.keys(True, True)) == set(expected.keys(True, True))
        for key, value in expected.items(True, True):
            assert torch.equal(drawn.get(key), value), key
    assert torch.equal(ours.get(3).get("pixels"), theirs.get(3).get("pixels"))  # an int: TorchRL's path


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["fast_yaw", "fast_yaw_pixels"])
def test_update_moves_everything_as_the_textbook_step_eager_and_compiled(experiment, monkeypatch):
    """make_update (Adam on autograd.grad, SoftUpdate inside, optionally one compiled graph with
    tensor-only guards) must move networks, targets and Adam state as DDPGLoss -> backward ->
    Adam.step -> SoftUpdate.step does, for pixels with the textbook CNN; a second compiled agent in
    the same process (another reward scale) must get its own graph, not the first one's constants."""
    cfg = typed(train_cfg(f"experiment={experiment}", "env.num_envs=2"), "train")
    env = make_train_env(**cfg.env_groups())
    agent_cfg = cfg.agent

    def fresh_agent():
        torch.manual_seed(0)
        return make_ddpg_agent(env, agent_cfg)

    batch = env.rollout(32, break_when_any_done=False).reshape(-1).select(*transition_keys(fresh_agent()))

    def textbook(scale):
        with monkeypatch.context() as patch:
            patch.setattr(ActorNet, "features", _textbook_cnn)
            agent = fresh_agent()
            losses = [textbook_step(agent, scale) for _ in range(3)]
        return torch.stack(losses), agent

    def textbook_step(agent, scale):
        b = batch.clone()
        b["next", "reward"] = b["next", "reward"] * scale
        td = agent.loss(b)
        agent.optim_actor.zero_grad()
        agent.optim_critic.zero_grad()
        (td["loss_actor"] + td["loss_value"]).backward()
        agent.optim_critic.step()
        agent.optim_actor.step()
        agent.target_updater.step()
        return torch.stack([td["loss_actor"], td["loss_value"]]).detach()

    def ours(scale, compile):
        agent = fresh_agent()
        step = make_update(agent, scale, compile)
        outs = [step(batch) for _ in range(3)]
        return torch.stack([torch.stack([o["loss/actor"], o["loss/critic"]]) for o in outs]), agent

    # the second agent with another reward scale checks its own graph on the state nets; the pixel
    # nets are held to the textbook at one scale (each compiled pixel graph costs ~1 min of CPU)
    for scale in (1e5, 1.0) if experiment == "fast_yaw" else (1e5,):
        ref_losses, ref = textbook(scale)
        for compile in (False, True):
            losses, agent = ours(scale, compile)
            torch.testing.assert_close(losses, ref_losses, rtol=1e-4, atol=1e-6)
            assert _moved_alike(agent, ref) < 1e-5, (scale, compile)
        assert _moved_alike(agent, fresh_agent()) > 1e-4  # it did move


@pytest.mark.slow
def test_annealed_learning_rates_reach_the_compiled_update():
    """agent.lr_end: each update, eager or compiled, steps with the rate for the frames so far (as
    if that rate were set as a float before the step), not the rate its graph was traced with."""
    cfg = typed(
        train_cfg("experiment=debug", "obs=state", "agent.lr_end=0.1", "agent.lr_annealing_frames=100"), "train"
    )
    env = make_train_env(**cfg.env_groups())
    frames = [0, 50, 100, 200]  # shares 1, 0.55, 0.1, 0.1

    def fresh_agent():
        torch.manual_seed(0)
        return make_ddpg_agent(env, cfg.agent)

    batch = env.rollout(32, break_when_any_done=False).reshape(-1).select(*transition_keys(fresh_agent()))

    def annealed(compile):
        agent = fresh_agent()
        anneal, step = lr_annealer(agent, cfg.agent), make_update(agent, 1.0, compile)
        for f in frames:
            anneal(f)
            step(batch)
        return agent

    def set_by_hand(shares):
        agent = fresh_agent()
        step = make_update(agent, 1.0, False)
        for share in shares:
            agent.optim_actor.param_groups[0]["lr"] = cfg.agent.lr_actor * share
            agent.optim_critic.param_groups[0]["lr"] = cfg.agent.lr_critic * share
            step(batch)
        return agent

    ref = set_by_hand([1.0, 0.55, 0.1, 0.1])
    for compile in (False, True):
        assert _moved_alike(annealed(compile), ref) < 1e-6, compile
    assert _moved_alike(set_by_hand([1.0] * 4), ref) > 1e-5  # the rates matter at this size


def _moved_alike(a, b) -> float:
    """Largest difference between two agents' networks, targets and optimizer states, relative
    to the size of the value (Adam's second moment is ~1e8 here)."""

    def rel(x, y):
        return ((x - y).abs().max() / (1 + y.abs().max())).item()

    diffs = [rel(x, y) for x, y in zip(a.loss.state_dict().values(), b.loss.state_dict().values())]
    for name in a.optimizers:
        for sa, sb in zip(a.optimizers[name].state.values(), b.optimizers[name].state.values()):
            diffs += [rel(sa[k], sb[k]) for k in ("step", "exp_avg", "exp_avg_sq")]
    return max(diffs)


def test_adam_on_a_gpu_steps_capturable_with_its_counts_there(monkeypatch):
    """With device=cuda the update's Adam is capturable, its step counts on the GPU (what the
    compiled graph assumes), so the annealed tensor lr steps without a host sync; a group restored
    from a CPU checkpoint gets its counts moved. No GPU here: fake CUDA tensors, on which a host
    sync raises. `Tensor.to(cuda)` is refused by a CPU build even on fake tensors, so it goes
    through the op it dispatches to."""
    from torch._subclasses.fake_tensor import FakeTensorMode

    from fishrl.update import _adam_apply, _adam_state

    def to(t, device=None, dtype=None):
        return torch.ops.aten._to_copy(t, device=device, dtype=dtype)

    monkeypatch.setattr(torch.Tensor, "to", to)
    with FakeTensorMode():
        w, b = (torch.nn.Parameter(torch.zeros(shape, device="cuda")) for shape in ((3, 2), (2,)))
        fresh, restored = torch.optim.Adam([w], lr=1e-3), torch.optim.Adam([b], lr=1e-3)
        # as a checkpoint of a CPU run restores it: the count on the CPU, not capturable
        restored.state[b] = {
            "step": torch.tensor(7.0),
            "exp_avg": torch.zeros_like(b),
            "exp_avg_sq": torch.zeros_like(b),
        }
        for optim, p in ((fresh, w), (restored, b)):
            _adam_state(optim)
            assert optim.param_groups[0]["capturable"] and optim.state[p]["step"].device.type == "cuda"
            optim.param_groups[0]["lr"] = torch.tensor(1e-3, device="cuda")  # as lr_annealer sets it
            with torch.no_grad():
                _adam_apply(optim, [torch.ones_like(p)])

    monkeypatch.undo()
    p = torch.nn.Parameter(torch.zeros(2))
    cpu = torch.optim.Adam([p], lr=1e-3)
    _adam_state(cpu)
    assert not cpu.param_groups[0]["capturable"] and cpu.state[p]["step"].device.type == "cpu"  # as before
    # a GPU run's checkpoint resumed on the CPU: its groups come back capturable, which eager Adam refuses there
    gpu_run = torch.optim.Adam([p], lr=1e-3, capturable=True)
    gpu_run.load_state_dict(cpu.state_dict() | {"param_groups": gpu_run.state_dict()["param_groups"]})
    assert gpu_run.param_groups[0]["capturable"]
    _adam_state(gpu_run)
    with torch.no_grad():
        _adam_apply(gpu_run, [torch.ones_like(p)])
    assert not gpu_run.param_groups[0]["capturable"] and float(gpu_run.state[p]["step"]) == 1.0


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", ["td3", "sac"])
def test_td3_and_sac_updates_move_everything_as_their_textbook_steps(algorithm):
    """make_update for TD3 (critic every update; actor and targets every policy_delay-th, from the
    same critic) and SAC (actor, twin critics and alpha, three Adam steps) must move networks,
    targets, log_alpha and Adam state as the loss -> backward -> Adam.step -> SoftUpdate.step of
    TorchRL's own recipe does, eager and compiled (the compiled graph drawing its random numbers
    as eager does: inductor's fallback_random)."""
    cfg = typed(train_cfg("experiment=ablations/yaw_hold", f"agent={algorithm}", "env.num_envs=2"), "train")
    env = make_train_env(**cfg.env_groups())

    def fresh_agent():
        torch.manual_seed(0)
        return make_agent(env, cfg.agent)

    batch = env.rollout(32, break_when_any_done=False).reshape(-1).select(*transition_keys(fresh_agent()))
    scale, n = cfg.agent.reward_scale, 4

    def textbook():
        agent = fresh_agent()
        b = batch.clone()
        b["next", "reward"] = b["next", "reward"] * scale
        losses = []
        for i in range(n):
            torch.manual_seed(100 + i)
            for optim in agent.optimizers.values():
                optim.zero_grad()
            if i % agent.policy_delay:  # TD3's critic-only update
                loss, _ = agent.loss.value_loss(b.clone())
                loss.backward()
                agent.optim_critic.step()
                losses.append(loss.detach())
                continue
            td = agent.loss(b.clone())
            sum(v for k, v in td.items() if k.startswith("loss_")).backward()
            for optim in agent.optimizers.values():
                optim.step()
            agent.target_updater.step()
            losses.append(td["loss_qvalue"].detach())
        return torch.stack(losses), agent

    def ours(compile):
        agent = fresh_agent()
        step = make_update(agent, scale, compile)
        losses = []
        for i in range(n):
            torch.manual_seed(100 + i)
            losses.append(step(batch)["loss/critic"])
            agent.loss.state_dict()  # a checkpoint between updates (SACLoss once broke here after compiling)
        return torch.stack(losses), agent

    ref_losses, ref = textbook()
    assert ("alpha" in ref.optimizers) == (algorithm == "sac") and ref.policy_delay == (2 if algorithm == "td3" else 1)
    for compile in (False, True):
        with torch._inductor.config.patch(fallback_random=True):
            losses, agent = ours(compile)
        torch.testing.assert_close(losses, ref_losses, rtol=1e-4, atol=1e-6)
        assert _moved_alike(agent, ref) < 1e-5, compile
    assert _moved_alike(agent, fresh_agent()) > 1e-4  # it did move


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", ["td3", "sac"])
def test_td3_and_sac_train_checkpoint_resume_and_evaluate(tmp_path, caplog, algorithm):
    """fishrl-train experiment=debug agent=td3|sac (pixels, the paper's CNN actor): trains, writes
    its optimizers (SAC: alpha's too) and card, resumes from its checkpoint to the end, and the
    policy it saved is evaluated by fishrl-eval; SAC's saved policy is its TanhNormal's
    deterministic action."""
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    from fishrl.eval_cli import run_eval
    from tests.test_eval import eval_cfg

    run = tmp_path / "run"
    first = train(train_cfg("experiment=debug", f"agent={algorithm}", "collector.total_frames=64"), run)
    state = torch.load(run / "checkpoints" / "training_state.pt", weights_only=True)
    assert set(state["optimizers"]) == ({"critic", "actor", "alpha"} if algorithm == "sac" else {"critic", "actor"})
    assert json.loads((run / "card.json").read_text())["algorithm"] == algorithm
    with caplog.at_level("INFO", logger="fishrl.run.checkpoint"):
        longer = train_cfg("experiment=debug", f"agent={algorithm}", "collector.total_frames=96", "resume=auto")
        again = train(longer, run)
    assert "at 64 frames" in caplog.text and again["frames"] == 96 and again["updates"] == first["updates"] + 32
    table = run_eval(eval_cfg(f"policy={run}", "eval=yaw_manoeuvre", "eval.duration_s=5"), tmp_path / "eval")
    assert len(table) == 1 and (tmp_path / "eval" / "yaw_manoeuvre.csv").exists()

    actor, spec, _ = load_policy(run / "checkpoints" / "policy.pt")
    assert spec.head == ("tanh_normal" if algorithm == "sac" else "deterministic")
    if algorithm == "sac":
        cfg = typed(train_cfg("experiment=debug", "agent=sac"), "train")
        env = make_train_env(**cfg.env_groups())
        agent = make_agent(env, cfg.agent)
        td = env.rollout(3, break_when_any_done=False)
        with set_exploration_type(ExplorationType.DETERMINISTIC):
            sampled = agent.exploration_policy(td.clone())["action"]
        torch.testing.assert_close(agent.actor(td.clone())["action"], sampled)
        with set_exploration_type(ExplorationType.RANDOM):
            assert not torch.allclose(agent.exploration_policy(td.clone())["action"], sampled)  # it explores


@pytest.mark.slow
@pytest.mark.parametrize("device", ["cpu", "auto"])
def test_device_cpu_and_auto_train_a_debug_run(tmp_path, device):
    final = train(train_cfg("experiment=debug", "collector.total_frames=32", f"device={device}"), tmp_path)
    assert final["frames"] == 32 and final["updates"] > 0
    actor, _, _ = load_policy(tmp_path / "checkpoints" / "policy.pt")  # loads on the CPU wherever it trained
    assert next(actor.parameters()).device.type == "cpu"


@pytest.mark.skipif(torch.cuda.is_available(), reason="a machine without a GPU")
def test_a_gpu_runs_config_builds_here_and_the_preflight_refuses_it_before_any_folder(tmp_path, capsys):
    """Configs are data: the typed config of a GPU run with a GPU-sized buffer (~150 GB of images)
    builds on this CPU machine (a login node) without error; fishrl-train refuses it at the
    preflight, before Hydra makes the run folder."""

    gpu_run = ["experiment=hold_pixels", "device=cuda", "buffer.size=4500000", "collector.total_frames=5000000"]
    cfg = typed(train_cfg(*gpu_run), "train")
    assert cfg.device == "cuda" and cfg.buffer.size == 4_500_000
    run = tmp_path / "run"
    with pytest.raises(SystemExit) as stop:
        check_before_run("train", [*gpu_run, f"hydra.run.dir={run}"])
    assert stop.value.code == 2 and "torch sees no CUDA GPU here" in capsys.readouterr().err and not run.exists()


def test_device_cuda_without_a_gpu_and_unknown_devices_are_refused(tmp_path):
    from fishrl.errors import ConfigError

    with pytest.raises(ConfigError, match="device = 'tpu' is unknown"):
        train(train_cfg("experiment=debug", "device=tpu"), tmp_path)
    if not torch.cuda.is_available():
        with pytest.raises(ConfigError, match="torch sees no CUDA GPU here; use device=cpu or device=auto"):
            train(train_cfg("experiment=debug", "device=cuda"), tmp_path / "cuda")


def pretend_gpus(monkeypatch, count: int = 1, current: int = 0, total_memory: int = 2**40):
    """torch.cuda's answers for `count` GPUs of `total_memory` bytes each (no GPU here); the
    returned object's `total_memory` can be changed afterwards."""
    import types

    gpu = types.SimpleNamespace(total_memory=total_memory)
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    monkeypatch.setattr(torch.cuda, "device_count", lambda: count)
    monkeypatch.setattr(torch.cuda, "current_device", lambda: current)
    monkeypatch.setattr(torch.cuda, "get_device_properties", lambda i: gpu)
    return gpu


def test_a_replay_buffer_on_a_gpu_is_held_to_the_gpus_memory_not_the_hosts(monkeypatch):
    """With device=cuda the in-memory buffer lives on the GPU (both image arrays allocated in full:
    a GPU commits what it allocates), so it is checked against the GPU's memory, before any work,
    and no longer counted against the host's RAM. No GPU here: torch.cuda's answers are stood in for."""
    from fishrl.errors import ConfigError
    from fishrl.run.preflight import check_machine

    gpu = pretend_gpus(monkeypatch, total_memory=8 * 2**30)
    # ~13 GB of images allocated at the first batch, though the run collects only 100k frames
    big = ["experiment=hold_pixels", "buffer.size=400000", "collector.total_frames=100000"]
    with pytest.raises(ConfigError, match=r"GiB of GPU memory \(cuda\), more than the GPU's 8.0 GiB.*buffer.size"):
        check_machine(typed(train_cfg(*big, "device=cuda"), "train"))
    check_machine(typed(train_cfg(*big, "device=cpu"), "train"))  # in RAM only the pages it writes: ~3 GB
    huge = ["experiment=hold_pixels", "buffer.size=100000000", "collector.total_frames=100000000"]  # ~3.3 TB
    with pytest.raises(ConfigError, match="GiB of RAM"):
        check_machine(typed(train_cfg(*huge, "device=cpu"), "train"))
    gpu.total_memory = 2**50
    check_machine(typed(train_cfg(*huge, "device=cuda"), "train"))  # on the GPU, not in the host's RAM


def test_a_card_names_the_gpu_a_run_used_and_a_gpu_past_the_last_is_refused(monkeypatch):
    from fishrl.config import device_name
    from fishrl.errors import ConfigError
    from fishrl.run.preflight import check_machine

    pretend_gpus(monkeypatch, count=2, current=1)
    monkeypatch.setattr(torch.cuda, "get_device_name", lambda i: f"GPU number {i}")
    assert device_name("cuda") == "cuda:1 (GPU number 1)" and device_name("cuda:0") == "cuda:0 (GPU number 0)"
    assert device_name("cpu") == "cpu"
    with pytest.raises(ConfigError, match=r"device = 'cuda:2' but torch sees 2 GPU\(s\) here: cuda:0 to cuda:1"):
        check_machine(typed(train_cfg("experiment=debug", "device=cuda:2"), "train"))


def test_distillation_on_a_gpu_is_refused_and_auto_distils_on_the_cpu(monkeypatch):
    """Distillation does not move its networks to a GPU: device=cuda is refused before any work,
    and device=auto on a machine with a GPU distils on the CPU."""
    from fishrl.errors import ConfigError
    from fishrl.run.preflight import run_device

    pretend_gpus(monkeypatch)
    with pytest.raises(ConfigError, match="distillation runs on the CPU"):
        typed(train_cfg("experiment=hold_pixels_distilled", "device=cuda"), "train")
    assert run_device(typed(train_cfg("experiment=hold_pixels_distilled", "device=auto"), "train")) == "cpu"
    assert run_device(typed(train_cfg("experiment=debug", "device=auto"), "train")) == "cuda"


@pytest.mark.slow
def test_an_mlflow_sweep_lands_in_one_store_with_flat_params_and_the_logged_scalars(tmp_path):
    """Two seeds of a multirun share the sweep's SQLite store; each run's params are one per config
    key (agent.lr_actor, ...), and its last logged loss/critic is the one in its metrics.csv."""
    mlflow = pytest.importorskip("mlflow")

    sweep = tmp_path / "sweep"
    cmd = [
        str(Path(sys.executable).parent / "fishrl-train"),
        "-m",
        "experiment=debug",
        "seed=0,1",
        "logger=mlflow",
        "collector.total_frames=32",
        f"hydra.sweep.dir={sweep}",
    ]
    result = forkcli.run(cmd, capture_output=True, text=True, timeout=1800, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    store = tmp_path / "outputs" / "mlflow.db"  # one store for the working directory, not one per run
    assert store.exists() and not list(sweep.rglob("mlflow.db"))
    mlflow.set_tracking_uri(f"sqlite:///{store}")
    runs = mlflow.search_runs(experiment_names=["debug"])
    assert len(runs) == 2
    assert sorted(runs["params.seed"]) == ["0", "1"] and set(runs["params.agent.lr_actor"]) == {"0.0001"}
    assert "params.agent" not in runs  # no stringified groups
    assert sorted(runs["tags.mlflow.runName"]) == ["debug_seed0", "debug_seed1"]  # not "chill-owl-867"
    assert set(runs["tags.experiment"]) == {"debug"} and sorted(runs["tags.seed"]) == ["0", "1"]
    last = sorted(pd.read_csv(d / "metrics.csv")["loss/critic"].dropna().iloc[-1] for d in sweep.glob("[0-9]*"))
    assert sorted(runs["metrics.loss/critic"]) == pytest.approx(last)
    single = forkcli.run(  # a single run from the same folder joins the same store
        [cmd[0], "experiment=debug", "seed=2", "logger=mlflow", "collector.total_frames=16", "hydra.run.dir=single"],
        capture_output=True,
        text=True,
        timeout=1800,
        cwd=tmp_path,
    )
    assert single.returncode == 0, single.stderr[-3000:]
    assert sorted(mlflow.search_runs(experiment_names=["debug"])["tags.mlflow.runName"])[-1] == "debug_seed2"


@pytest.mark.slow
def test_tensorboard_writes_the_hyper_parameters_into_the_runs_own_event_file(tmp_path):
    """TorchRL's log_hparams (SummaryWriter.add_hparams) put them in a timestamped sub-run with no
    metrics; ours go into the run's own event file, beside its scalars, for the HParams table."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    train(train_cfg("experiment=debug", "obs=state", "logger=tensorboard", "collector.total_frames=32"), tmp_path)
    runs = [p for p in (tmp_path / "tensorboard").rglob("*") if p.is_dir() and list(p.glob("events.out.*"))]
    assert len(runs) == 1, runs  # no second, metric-less run for the hyper-parameters
    events = EventAccumulator(str(runs[0]), size_guidance={"tensors": 0})
    events.Reload()
    assert "loss/critic" in events.Tags()["scalars"]
    assert "_hparams_/session_start_info" in events.PluginTagToContent("hparams")
    content = events.PluginTagToContent("hparams")["_hparams_/session_start_info"]
    assert b"agent.lr_actor" in content and b"run.experiment" in content


def test_a_checkpoints_sittings_reach_the_card_only_as_plain_records():
    """`sittings` comes from a file a user may hand over: anything but a list of flat records of
    strings, numbers and None (what `start_sitting` writes) is dropped, not shipped into card.json."""
    from fishrl.run.state import TrainState

    counters = dict.fromkeys(("frames", "updates", "episodes", "iteration"), 0)
    saved = [{"started": "now", "frames_at_start": 0, "commit": None}, {"x": object()}, "text", {1: 2}, {"y": [1]}]
    assert TrainState.resumed(counters, {}, {"sittings": saved}).sittings == [saved[0]]
    assert TrainState.resumed(counters, {}, {"sittings": "not a list"}).sittings == []


@pytest.mark.slow
def test_same_seed_gives_identical_eval_tables_and_training_metrics(tmp_path):
    a = train(compose_config("train", "experiment=debug", "collector.total_frames=48"), tmp_path / "a")
    b = train(compose_config("train", "experiment=debug", "collector.total_frames=48"), tmp_path / "b")
    ma, mb = (pd.read_csv(tmp_path / d / "metrics.csv") for d in ("a", "b"))
    keep = [c for c in ma.columns if not c.startswith("time/")]
    pd.testing.assert_frame_equal(ma[keep], mb[keep])
    assert a["frames"] == b["frames"]
    policy = tmp_path / "a" / "checkpoints" / "policy.pt"
    for suite in ("yaw_grid", "yaw_manoeuvre"):
        ea = run_eval(
            compose_config("evaluate", f"policy={policy}", f"eval={suite}", "eval.duration_s=10"), tmp_path / "e1"
        )
        eb = run_eval(
            compose_config("evaluate", f"policy={policy}", f"eval={suite}", "eval.duration_s=10"), tmp_path / "e2"
        )
        pd.testing.assert_frame_equal(ea, eb)
        assert (tmp_path / "e1" / f"{suite}_trajectories.csv").read_bytes() == (
            tmp_path / "e2" / f"{suite}_trajectories.csv"
        ).read_bytes()


@pytest.mark.slow
def test_physics_fault_in_training_is_contained(tmp_path):
    final = train(
        compose_config(
            "train", "experiment=debug", "obs=state", "fish.J_z=1e-30", "fish.K_M=0.0", "collector.total_frames=48"
        ),
        tmp_path,
    )
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    assert metrics["train/physics_faults"].sum() > 0
    assert torch.isfinite(torch.tensor(metrics["loss/critic"].dropna().to_numpy())).all()
    assert final["frames"] == 48
