"""The fast pixel route (fishrl/distill.py): DAgger from a shipped state policy into the CNN actor."""

from __future__ import annotations

import contextlib
import copy
import json
import shutil

import pytest
import torch
from conftest import compose_config

from fishrl.agents import CheckpointError, load_policy
from fishrl.config import typed
from fishrl.distill import Aggregate, fit, load_teacher
from fishrl.errors import ConfigError
from fishrl.run.preflight import check_teachers
from fishrl.run.signals import StopOnSignal
from fishrl.train import train

TEACHER = "docs/runs/yaw_hold_l1_stronger_seed0/checkpoints/policy_best.pt"
PIXEL_POLICY = "docs/runs/fast_yaw_pixels/checkpoints/policy_best.pt"
COMMANDED_TEACHER = "docs/runs/agent/agent_commanded_seed0/checkpoints/policy_best.pt"
TINY = (
    "experiment=ablations/hold_pixels_fast",
    "env.num_envs=2",
    "collector.frames_per_batch=2",
    "obs.size=32",
    "obs.rho=1.5",  # the whole fish in 32 px
    "torch_threads=1",
    "progress_bar=false",
    "distill.frames_per_iteration=8",
    "distill.updates_per_iteration=3",
    "distill.batch_size=4",
    "distill.dataset_size=16",
    "validation.step_deg=120",
    "validation.duration_s=2",
)


@pytest.fixture(autouse=True)
def _repo_root(monkeypatch, request):
    monkeypatch.chdir(request.config.rootpath)  # the preset names its teacher from the repository root


def tiny(*overrides: str):
    return typed(compose_config("train", *TINY, *overrides), "train")


@pytest.mark.slow
def test_a_distilled_run_writes_a_pixel_policy_and_a_card_that_names_its_teacher(tmp_path):
    final = train(tiny("distill.iterations=2", "validation.keep_each=true"), tmp_path)
    assert final["frames"] == 16 and final["updates"] == 6 and final["iterations"] == 2
    each = sorted((tmp_path / "checkpoints" / "validated").glob("policy_*.pt"))  # one per round, in order
    assert [load_policy(p)[2]["frames"] for p in each] == [8, 16]
    final_path = tmp_path / "checkpoints" / "policy.pt"
    last, final_policy = (load_policy(p)[0].module.state_dict() for p in (each[-1], final_path))
    assert all(torch.equal(v, final_policy[k]) for k, v in last.items())
    _, spec, meta = load_policy(tmp_path / "checkpoints" / "policy_best.pt")
    assert spec.obs_mode == "pixels" and spec.image_size == 32 and "validation" in meta
    card = json.loads((tmp_path / "card.json").read_text())
    assert card["algorithm"] == "distill"
    assert card["teacher"]["policy"] == TEACHER and card["teacher"]["experiment"] == "yaw_hold_l1_stronger"
    assert card["teacher"]["wall_s"] > 0  # the teacher's own training, counted apart
    rows = (tmp_path / "metrics.csv").read_text().splitlines()
    assert len(rows) == 3 and "distill/loss" in rows[0] and "eval/held_5deg_last" in rows[0]
    import pandas as pd

    lr = pd.read_csv(tmp_path / "metrics.csv")["distill/lr"].tolist()  # 1e-3 falling to 1e-4 over 6 steps
    assert lr == pytest.approx([1e-3 * (1 - 0.9 * 2 / 6), 1e-3 * (1 - 0.9 * 5 / 6)])


class StopAtCall:
    """StopOnSignal's stand-in: a signal arrives just before the `at`-th look at `requested` (`fit`
    looks once a step, the loop once after each round)."""

    def __init__(self, at: int) -> None:
        self.at, self.calls = at, 0

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> bool:
        return False

    def interruptible(self):
        return contextlib.nullcontext()  # a validation is not what this stand-in stops

    @property
    def requested(self) -> bool:
        self.calls += 1
        return self.calls >= self.at


@pytest.mark.slow
@pytest.mark.parametrize("at", [4, 6], ids=["between_rounds", "mid_round"])
def test_a_stopped_distillation_resumed_ends_where_a_straight_one_does(tmp_path, monkeypatch, at):
    """Stopped at the start of round 2, or after its first step (3 steps a round), then resumed with
    the same command: the same weights, learning rates and metrics rows as a straight run (the
    auxiliary head and the weights' average on, so the head's weights, scale and losses and the
    weights Adam steps beside their average are restored too)."""
    run = ("distill.iterations=3", "distill.aux_weight=1", "distill.average=0.5")
    train(tiny(*run), tmp_path / "straight")
    with monkeypatch.context() as patch:
        patch.setattr("fishrl.train.StopOnSignal", lambda: StopAtCall(at))
        final = train(tiny(*run), tmp_path / "split")
    assert final["stopped_early"] and final["updates"] == (3 if at == 4 else 4)
    train(tiny(*run, "resume=auto"), tmp_path / "split")
    a = torch.load(tmp_path / "straight/checkpoints/policy.pt", weights_only=True)["state_dict"]
    b = torch.load(tmp_path / "split/checkpoints/policy.pt", weights_only=True)["state_dict"]
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    straight = (tmp_path / "straight/metrics.csv").read_text().splitlines()
    split = (tmp_path / "split/metrics.csv").read_text().splitlines()
    assert len(split) == len(straight) == 4  # no round lost or logged twice
    # a resumed round logs its steps and its collection
    for column in ("distill/loss", "distill/aux_loss", "train/faults"):
        k = straight[0].split(",").index(column)
        assert [r.split(",")[k] for r in split] == [r.split(",")[k] for r in straight], column
    # the card says it ran in two sittings: the second began at the first's frames and data (the
    # stop mid-round came after round 2's collection)
    sittings, stop = json.loads((tmp_path / "split" / "card.json").read_text())["sittings"], 8 if at == 4 else 16
    frames = [(s["frames_at_start"], s["frames_at_end"], s["buffer_rows_at_start"]) for s in sittings]
    assert frames == [(0, stop, 0), (stop, 24, stop)]
    # the second sitting began with the first one's seconds, exactly (unrounded: a short sitting on
    # a fast machine is still more than zero), and the card's total is both sittings'
    assert sittings[1]["wall_s_before"] == sittings[0]["wall_s"] > 0
    card = json.loads((tmp_path / "split" / "card.json").read_text())
    assert card["wall_s"] == pytest.approx(sittings[0]["wall_s"] + sittings[1]["wall_s"], abs=0.051)
    assert len(json.loads((tmp_path / "straight" / "card.json").read_text())["sittings"]) == 1


def test_fitting_brings_the_students_action_error_down():
    torch.manual_seed(0)
    from fishrl.agents.networks import ActorNet
    from fishrl.config import ActorConfig

    net = ActorNet(3, 32, ActorConfig(conv_channels=2, hidden=[16]), v_max=25.0)
    g = torch.Generator().manual_seed(0)
    pixels = torch.randint(0, 256, (64, 1, 32, 32), dtype=torch.uint8, generator=g)
    vector = torch.randn(64, 3, generator=g)
    target = 20.0 * torch.tanh(vector[:, :2])  # a function of what the student sees
    data = Aggregate(64)
    data.add({"pixels": pixels, "observation": vector, "target": target})
    keys = ["pixels", "observation"]

    def error() -> float:
        with torch.no_grad():
            return float(((net(pixels, vector) - target) / 25.0).pow(2).mean())

    before = error()
    with StopOnSignal() as stop:
        losses, aux_losses = fit(net, torch.optim.Adam(net.parameters(), lr=3e-3), data, keys, 300, 32, 25.0, g, stop)
    assert len(losses) == 300 and error() < before / 4 and aux_losses == []


def test_the_averaged_student_follows_adams_weights_by_one_minus_the_decay_a_step():
    """distill.average: after each Adam step the averaged weights move towards the stepped ones by
    1 - decay, and the stepped ones are Adam's alone (the average does not feed back)."""
    torch.manual_seed(0)
    from fishrl.agents.networks import ActorNet
    from fishrl.config import ActorConfig

    online = ActorNet(3, 32, ActorConfig(conv_channels=2, hidden=[16]), v_max=25.0)
    averaged = copy.deepcopy(online)
    plain = copy.deepcopy(online)
    g = torch.Generator().manual_seed(0)
    data = Aggregate(16)
    data.add({
        "pixels": torch.randint(0, 256, (16, 1, 32, 32), dtype=torch.uint8, generator=g),
        "observation": torch.randn(16, 3, generator=g),
        "target": torch.randn(16, 2, generator=g),
    })  # fmt: skip
    keys = ["pixels", "observation"]
    start = [p.detach().clone() for p in averaged.parameters()]
    with StopOnSignal() as stop:
        fit(online, torch.optim.Adam(online.parameters(), lr=1e-2), data, keys, 1, 8, 25.0,
            torch.Generator().manual_seed(1), stop, average=(averaged, 0.75))  # fmt: skip
        fit(plain, torch.optim.Adam(plain.parameters(), lr=1e-2), data, keys, 1, 8, 25.0,
            torch.Generator().manual_seed(1), stop)  # fmt: skip
    for a, p, q, s in zip(averaged.parameters(), online.parameters(), plain.parameters(), start, strict=True):
        assert torch.equal(p, q)  # Adam's step is the same with or without an average beside it
        assert torch.allclose(a, s + 0.25 * (p - s))
    assert not all(torch.equal(a, p) for a, p in zip(averaged.parameters(), online.parameters(), strict=True))


def test_the_auxiliary_head_learns_to_read_the_joints_off_the_image():
    """distill.aux_weight: the head's error on what the image shows falls (through the CNN too)."""
    torch.manual_seed(0)
    from fishrl.agents.networks import ActorNet
    from fishrl.config import ActorConfig
    from fishrl.distill import JointsHead

    net = ActorNet(3, 32, ActorConfig(conv_channels=2, hidden=[16]), v_max=25.0)
    head = JointsHead(net.feature_dim)
    g = torch.Generator().manual_seed(0)
    pixels = torch.randint(0, 256, (64, 1, 32, 32), dtype=torch.uint8, generator=g)
    joints = (pixels[:, 0, :4, :4].float().mean((1, 2)).unsqueeze(-1).repeat(1, 4) - 127.5) / 64  # off the image
    data = Aggregate(64)
    data.add(
        {
            "pixels": pixels,
            "observation": torch.randn(64, 3, generator=g),
            "target": torch.zeros(64, 2),
            "joints": joints,
        }
    )
    head.scale.copy_(joints.std(0))

    def error() -> float:
        with torch.no_grad():
            return float(head.loss(net.features(pixels), joints))

    before = error()
    params = list(net.parameters()) + list(head.parameters())
    with StopOnSignal() as stop:
        _, aux_losses = fit(
            net,
            torch.optim.Adam(params, lr=3e-3),
            data,
            ["pixels", "observation"],
            300,
            32,
            25.0,
            g,
            stop,
            aux=(head, 1.0),
        )
    assert len(aux_losses) == 300 and error() < before / 4


def test_the_aggregate_drops_its_oldest_rounds_and_draws_rows_that_belong_together():
    data = Aggregate(10)
    for i in range(4):  # rounds of 4 frames: the first two are dropped
        rows = torch.arange(4.0) + 10 * i
        data.add({"observation": rows.unsqueeze(-1), "target": rows.unsqueeze(-1).repeat(1, 2)})
    assert len(data) == 8 and float(data.chunks[0]["observation"][0]) == 20.0
    drawn = data.sample(50, torch.Generator().manual_seed(1))
    assert torch.equal(drawn["target"][:, 0], drawn["observation"][:, 0])  # one frame's inputs and label
    assert set(drawn["observation"].flatten().tolist()) <= {20.0, 21.0, 22.0, 23.0, 30.0, 31.0, 32.0, 33.0}


def test_a_pixel_policy_is_refused_as_a_teacher_and_a_missing_one_before_any_work(tmp_path):
    with pytest.raises(CheckpointError, match="must be an obs=state policy"):
        load_teacher(PIXEL_POLICY, 11)
    with pytest.raises(ConfigError, match=r"distill\.teacher = 'nowhere\.pt' is not a file"):
        check_teachers(tiny("distill.teacher=nowhere.pt"))  # the preflight's: configs are data
    with pytest.raises(CheckpointError, match="must be an obs=state policy"):
        train(tiny(f"distill.teacher={PIXEL_POLICY}"), tmp_path)
    commanded = ("task.speed_command.enabled=true", "task.terminate_on_speed=false")
    speeds = r"\{'hold': 0.0, 'go': 2.0\}"
    with pytest.raises(CheckpointError, match=rf"trained with the commanded speeds None, .* gives {speeds}"):
        train(tiny(*commanded), tmp_path)  # the hold teacher never saw a commanded speed
    assert not (tmp_path / "config.yaml").exists() and not (tmp_path / "checkpoints").exists()
    with pytest.raises(CheckpointError, match=rf"trained with the commanded speeds {speeds}, .* gives None"):
        load_teacher(COMMANDED_TEACHER, 11)


def test_the_hold_weight_counts_the_steps_near_the_target_more():
    """distill.hold_weight: rows within hold_deg of the target weigh `hold_weight`, the others 1;
    at 1 the error is the plain mean squared action error in units of V_max."""
    from torch.nn import functional as F

    from fishrl.distill import action_error

    pred = torch.tensor([[5.0, 5.0], [10.0, 10.0]])
    target = torch.tensor([[5.0, 5.0], [0.0, 0.0]])  # exact near the target, 10 V off far from it
    obs = torch.tensor([[0.05, 0.0], [1.0, 0.0]])  # theta_e: 2.9 deg, 57 deg
    plain = action_error(pred, target, obs, 25.0)
    assert plain == pytest.approx(float(F.mse_loss(pred / 25.0, target / 25.0)))
    assert action_error(pred, target, obs, 25.0, (3.0, 10.0)) == pytest.approx(0.16 / 4)  # (3 * 0 + 1 * 0.16) / 4
    assert action_error(pred, target, obs, 25.0, (3.0, 1.0)) == pytest.approx(0.16 / 2)  # nothing within 1 deg


def test_two_teachers_label_the_hold_rows_with_the_hold_policy_shown_its_own_speed():
    """distill.hold_teacher: a row whose v* is the command's hold is the hold teacher's action on
    the state with v* set to the speed it was trained on; every other row is the go teacher's."""
    from fishrl.distill import SPEED_TARGET, CommandedTeachers, trained_speed

    hold = load_teacher(TEACHER, 11)
    go = load_teacher(COMMANDED_TEACHER, 11, {"hold": 0.0, "go": 2.0})
    assert trained_speed(TEACHER) == 2.0  # task.targets.speed in its run's config.yaml
    pair = CommandedTeachers(hold, 2.0, go, 0.0)
    g = torch.Generator().manual_seed(0)
    state = torch.randn(6, 11, generator=g)
    state[:, SPEED_TARGET] = torch.tensor([0.0, 2.0, 0.0, 2.0, 2.0, 0.0])
    shown = state.clone()
    shown[:, SPEED_TARGET] = 2.0
    labels = pair(state)
    in_hold = state[:, SPEED_TARGET] == 0.0
    assert torch.equal(labels[in_hold], hold(shown)[in_hold])
    assert torch.equal(labels[~in_hold], go(state)[~in_hold])
    assert not torch.allclose(hold(shown), go(state))  # the two teachers act differently on these rows
    assert torch.equal(state[:, SPEED_TARGET], torch.tensor([0.0, 2.0, 0.0, 2.0, 2.0, 0.0]))  # not written to
    from fishrl.agents.networks import speed_command_of
    from fishrl.distill import make_teacher

    cfg = typed(compose_config("train", "experiment=ablations/agent_commanded_distilled", "seed=1"), "train")
    preset = make_teacher(cfg.distill, 11, speed_command_of(cfg.task))  # the preset's pair, of its seed
    assert isinstance(preset, CommandedTeachers) and (preset.hold_speed, preset.command_hold) == (2.0, 0.0)
    assert torch.equal(preset(state)[in_hold], load_teacher(cfg.distill.hold_teacher, 11)(shown)[in_hold])


def test_a_hold_teacher_needs_a_go_teacher_and_commanded_speeds_before_any_work(tmp_path):
    with pytest.raises(ConfigError, match="distill.hold_teacher labels the hold episodes of task.speed_command"):
        tiny(f"distill.hold_teacher={TEACHER}")
    with pytest.raises(ConfigError, match="set distill.teacher too"):
        tiny("distill.teacher=null", f"distill.hold_teacher={TEACHER}")
    with pytest.raises(ConfigError, match="distill.hold_teacher = 'nowhere.pt' is not a file"):
        commanded = ("task.speed_command.enabled=true", "task.terminate_on_speed=false")
        check_teachers(tiny(*commanded, "distill.hold_teacher=nowhere.pt"))
    from fishrl.distill import trained_speed

    lone = tmp_path / "policy_best.pt"
    shutil.copy(TEACHER, lone)  # a checkpoint outside its run folder: no config.yaml
    with pytest.raises(CheckpointError, match="its v\\* is read from .*config.yaml"):
        trained_speed(lone)


@pytest.mark.slow
def test_a_distilled_card_records_the_first_round_that_met_the_targets(tmp_path, monkeypatch):
    """`time_to_target` in a distilled run's card: the frames of the first round whose validation
    met the hold targets, kept in the checkpoint so a resumed run does not move it."""
    import fishrl.train as train_module  # the one loop validates every learner

    met = {"settled": 3.0, "sse_within_5deg": 3.0, "held_5deg_last": 3.0, "median_swing_deg": 9.0, "targets": 3.0}
    summaries = iter([{**met, "held_5deg_last": 2.0}, met, met])
    monkeypatch.setattr(train_module, "validate_policy", lambda *_: {"mean_last_abs_max_deg": 3.0, **next(summaries)})
    first = train(tiny("distill.iterations=2"), tmp_path)
    assert first["time_to_target"]["frames"] == 16 and 0 < first["time_to_target"]["wall_s"] <= first["wall_s"]
    final = train(tiny("distill.iterations=3", "resume=auto"), tmp_path)
    assert json.loads((tmp_path / "card.json").read_text())["time_to_target"] == final["time_to_target"]
    assert final["time_to_target"] == first["time_to_target"]
