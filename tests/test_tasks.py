"""Tasks and reward: waypoint switching, the CTE formula, line convergence, termination, Eq 22."""

from __future__ import annotations

import dataclasses
import math

import pytest
import torch

from fishrl.controllers import StrokeHeadingController
from fishrl.envs.factory import make_core
from fishrl.errors import ConfigError
from fishrl.reward import LQRReward, RewardConfig
from fishrl.tasks import LineTask, WaypointsTask, YawTask, make_task, wrap_angle
from fishrl.tasks.line import LineConfig
from fishrl.tasks.waypoints import WaypointsConfig
from fishrl.tasks.yaw import YawConfig


def test_wrap_angle_range():
    a = torch.tensor([0.0, math.pi, -math.pi, 3 * math.pi, -3 * math.pi + 1e-3, 7.0, -7.0], dtype=torch.float64)
    w = wrap_angle(a)
    assert (w > -math.pi).all() and (w <= math.pi).all()
    assert w[1] == pytest.approx(math.pi) and w[2] == pytest.approx(math.pi)
    torch.testing.assert_close(torch.cos(w), torch.cos(a))


def test_waypoint_switches_within_1cm():
    task = WaypointsTask(3, WaypointsConfig(waypoints=[[10.0, 0.0], [10.0, 10.0]], radius=1.0))
    task.reset(torch.ones(3, dtype=torch.bool), torch.Generator())
    pose = torch.tensor(
        [[9.05, 0.0, 0.0], [8.95, 0.0, 0.0], [10.0, 1.0, 0.0]], dtype=torch.float64
    )  # exactly 1 cm: not yet
    theta_star = task.target_heading(pose)
    assert task.current.tolist() == [1, 0, 0]
    assert theta_star[0] == pytest.approx(math.atan2(10.0, 0.95))  # aims at the next one at once
    assert theta_star[1] == pytest.approx(0.0)
    # cyclic: after the last waypoint comes the first
    task.target_heading(torch.tensor([[10.0, 9.5, 0.0]] * 3, dtype=torch.float64))
    assert task.current[0].item() == 0 and task.reached[0].item() == 2


def test_cross_track_error_formula_and_target_heading():
    task = LineTask(2, LineConfig(g=[1.0, -2.0, 3.0]))
    pose = torch.tensor([[1.0, 2.0, 0.0], [-4.0, 30.0, 0.0]], dtype=torch.float64)
    cte = task.cross_track_error(pose)
    expected = [(1 - 4 + 3) / math.sqrt(5), (-4 - 60 + 3) / math.sqrt(5)]
    torch.testing.assert_close(cte, torch.tensor(expected, dtype=torch.float64))
    theta = task.target_heading(pose)
    base = math.atan2(-1.0, -2.0)
    assert theta[0].item() == pytest.approx(base)
    assert theta[1].item() == pytest.approx(base + math.radians(2.0) * 10.0)  # CTE clipped at -10


def test_line_following_converges_with_a_heading_controller():
    """The printed sign of the CTE correction converges (SPEC: flip it if it diverges)."""
    core = make_core(task={"name": "line"}, obs={"mode": "state"}, env={"num_envs": 4, "t_total": 300})
    out = core.reset()
    start = out["info"]["cte"].abs().clone()
    controller = StrokeHeadingController(amplitude=25.0)
    for _ in range(600):
        out = core.step(controller(out["observation"]))
    end = out["info"]["cte"].abs()
    assert (start >= 5).all() and (end < 2.0).all(), end
    assert (out["info"]["x"] > 50).all()  # and it swims along the line (+x)
    # the flipped sign diverges
    flipped = make_core(
        task={"name": "line", "correction_sign": 1.0},
        obs={"mode": "state"},
        env={"num_envs": 4, "t_total": 300},
    )
    out = flipped.reset()
    controller.reset()
    for _ in range(600):
        out = flipped.step(controller(out["observation"]))
    assert (out["info"]["cte"].abs() > end + 3).all()


def test_yaw_termination_rule():
    task = YawTask(4, YawConfig(threshold_deg=10.0))
    err = torch.tensor([math.radians(9.9), math.radians(10.5), math.radians(-9.0), 0.5], dtype=torch.float64)
    speed = torch.tensor([0.1, 0.1, 0.1, 2.0], dtype=torch.float64)
    assert task.terminated(err, speed).tolist() == [True, False, True, True]
    hold = YawTask(4, YawConfig(terminate_on_target=False))
    assert hold.terminated(err, speed).tolist() == [False, False, False, True]


def test_yaw_initial_headings_uniform_and_fixed():
    g = torch.Generator().manual_seed(0)
    task = YawTask(2000)
    pose = task.reset(torch.ones(2000, dtype=torch.bool), g)
    assert pose[:, :2].abs().max() == 0
    assert pose[:, 2].min() > -math.pi and pose[:, 2].max() < math.pi and pose[:, 2].std() > 1.7
    fixed = YawTask(3, YawConfig(init_theta_deg=[-178.0]))
    assert torch.rad2deg(fixed.reset(torch.ones(3, dtype=torch.bool), g)[:, 2]).tolist() == pytest.approx([-178.0] * 3)


def test_unknown_task_and_keys():
    with pytest.raises(ConfigError, match="task.name = 'swim'"):
        make_task({"name": "swim"}, 1)
    with pytest.raises(ConfigError, match="unknown key 'task.treshold_deg'.*threshold_deg"):
        make_task({"name": "yaw", "treshold_deg": 5}, 1)


def test_reward_terms_and_eq_22():
    cfg = RewardConfig()
    reward = LQRReward(cfg)
    err = torch.tensor([0.5, -3.0], dtype=torch.float64)
    omega_e = torch.tensor([0.2, -1.0], dtype=torch.float64)
    alpha_e = torch.tensor([0.01, 0.3], dtype=torch.float64)
    speed_e = torch.tensor([1.9, 1.5], dtype=torch.float64)
    volts = torch.tensor([[10.0, 0.0, 0.0, 25.0], [0.0, 5.0, 20.0, 0.0]], dtype=torch.float64)
    u = torch.tensor([[-10.0, 25.0], [5.0, -20.0]], dtype=torch.float64)
    total, terms = reward(err, omega_e, alpha_e, speed_e, volts, u)
    eta = cfg.eta
    by_hand = {  # Q = diag(2, 0.05, 2000, 0.01) on [theta, omega, alpha, v]; R = 0.001 on V1 and V3
        "heading": [-eta * 2 * 0.25, -eta * 2 * 9.0],
        "yaw_rate": [-eta * 0.05 * 0.04, -eta * 0.05 * 1.0],
        "angle_of_attack": [-eta * 2000 * 1e-4, -eta * 2000 * 0.09],
        "speed": [-eta * 0.01 * 3.61, -eta * 0.01 * 2.25],
        "effort": [-eta * 0.001 * 100, -eta * 0.001 * 400],
    }
    assert list(cfg.Q) == [2.0, 0.05, 2000.0, 0.01] and list(cfg.R) == [0.001, 0.0, 0.001, 0.0]
    for name, values in by_hand.items():  # relative only: eta is small, so an absolute tolerance hides terms
        torch.testing.assert_close(terms[name], torch.tensor(values, dtype=torch.float64), rtol=1e-12, atol=0)
    torch.testing.assert_close(
        total, sum(torch.tensor(v, dtype=torch.float64) for v in by_hand.values()), rtol=1e-12, atol=0
    )
    # R on voltages weighs V1 and V3 only; on inputs, both inputs
    assert terms["effort"][0].item() == pytest.approx(-cfg.eta * 0.001 * 100)
    on_inputs = LQRReward(RewardConfig(R=[0.001, 0.001], effort_on="inputs"))
    _, t2 = on_inputs(err, omega_e, alpha_e, speed_e, volts, u)
    assert t2["effort"][0].item() == pytest.approx(-cfg.eta * 0.001 * (100 + 625))
    # heading_abs adds -eta * k * abs(theta_e) to the heading term, and nothing else
    _, t3 = LQRReward(RewardConfig(heading_abs=0.5))(err, omega_e, alpha_e, speed_e, volts, u)
    torch.testing.assert_close(
        t3["heading"], torch.tensor(by_hand["heading"], dtype=torch.float64) - eta * 0.5 * err.abs(), rtol=1e-12, atol=0
    )
    for name in ("yaw_rate", "angle_of_attack", "speed", "effort"):
        assert torch.equal(t3[name], terms[name])


def test_the_hold_bonus_pays_eta_times_its_weight_inside_its_band_and_nothing_outside():
    """reward.hold_bonus adds +eta * hold_bonus to the heading term while abs(theta_e) < hold_deg,
    on either side of the target; 0 leaves Eq 22 bit for bit."""
    import math

    err = torch.tensor([0.0, math.radians(2.9), -math.radians(2.9), math.radians(3.1), -2.0], dtype=torch.float64)
    zero, volts, u = torch.zeros(5), torch.zeros(5, 4), torch.zeros(5, 2)
    plain, plain_terms = LQRReward(RewardConfig(heading_abs=8.0))(err, zero, zero, zero, volts, u)
    cfg = RewardConfig(heading_abs=8.0, hold_bonus=6.0, hold_deg=3.0)
    total, terms = LQRReward(cfg)(err, zero, zero, zero, volts, u)
    inside = torch.tensor([1.0, 1.0, 1.0, 0.0, 0.0], dtype=torch.float64)
    torch.testing.assert_close(terms["heading"], plain_terms["heading"] + cfg.eta * 6.0 * inside, rtol=1e-12, atol=0)
    torch.testing.assert_close(total, plain + cfg.eta * 6.0 * inside, rtol=1e-12, atol=0)
    unset, _ = LQRReward(RewardConfig(heading_abs=8.0, hold_deg=3.0))(err, zero, zero, zero, volts, u)
    assert torch.equal(unset, plain)
    # hold_bonus_max_speed = 0: the bonus pays where v* = 0 (hold episodes) and not where v* = 2 (go)
    v_star = torch.tensor([0.0, 2.0, 0.0, 0.0, 0.0], dtype=torch.float64)
    hold_only = RewardConfig(heading_abs=8.0, hold_bonus=6.0, hold_deg=3.0, hold_bonus_max_speed=0.0)
    total, _ = LQRReward(hold_only)(err, zero, zero, zero, volts, u, v_star)
    torch.testing.assert_close(total, plain + cfg.eta * 6.0 * inside * (v_star == 0), rtol=1e-12, atol=0)
    everywhere, _ = LQRReward(cfg)(err, zero, zero, zero, volts, u, v_star)  # inf: v* is not read
    with pytest.raises(ValueError, match="pass speed_target"):  # never the bonus everywhere, silently
        LQRReward(hold_only)(err, zero, zero, zero, volts, u)
    torch.testing.assert_close(everywhere, plain + cfg.eta * 6.0 * inside, rtol=1e-12, atol=0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"Q": [1.0, 2.0]}, "reward.Q has 2 entries"),
        ({"R": [0.001, 0.001]}, "reward.R has 2 entries"),
        ({"effort_on": "inputs"}, "needs 2"),
        ({"effort_on": "power"}, "reward.effort_on"),
        ({"eta": 0.0}, "eta = 0.0 must be > 0"),
        ({"heading_abs": -1.0}, "reward.heading_abs = -1.0 must be a finite number >= 0"),
        ({"hold_bonus": -1.0}, r"reward.hold_bonus = -1.0 must be >= 0"),
        ({"hold_deg": 0.0}, r"reward.hold_deg = 0.0 > 0"),
        ({"hold_bonus": float("nan")}, r"reward.hold_bonus = nan"),
        ({"hold_bonus_max_speed": -1.0}, r"reward.hold_bonus_max_speed = -1.0 must be a speed >= 0 cm/s"),
        ({"hold_bonus_max_speed": float("nan")}, r"reward.hold_bonus_max_speed = nan"),
    ],
)
def test_bad_reward_config(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        RewardConfig(**kwargs)


def test_partial_reset_does_not_advance_the_other_fishs_waypoints():
    core = make_core(
        task={"name": "waypoints", "waypoints": [[0.0, 0.5], [5.0, 5.0], [9.0, 9.0]]},
        obs={"mode": "state"},
        env={"num_envs": 2},
    )
    core.reset()
    assert core.task.current.tolist() == [1, 1]
    core.state[1, :2] = torch.tensor([5.0, 5.2], dtype=core.state.dtype)  # fish 1 sits on waypoint 2
    core.reset(torch.tensor([True, False]))
    assert core.task.current.tolist() == [1, 1] and core.task.reached.tolist() == [1, 1]


def test_line_following_converges_on_an_oblique_line_too():
    """The line x - y + 4 = 0 (45 deg, off the origin) from both sides: the fish ends on it and
    swims along it in the line's direction atan2(-g1, g2) = -135 deg."""
    g = [1.0, -1.0, 4.0]
    poses = [[0.0, -6.0, 0.0], [-6.0, 8.0, 90.0]]
    core = make_core(
        task={"name": "line", "g": g, "init_poses": poses}, obs={"mode": "state"}, env={"num_envs": 2, "t_total": 300}
    )
    out = core.reset()
    start = out["info"]["cte"].abs().clone()
    controller = StrokeHeadingController(amplitude=25.0)
    x0, y0 = out["info"]["x"].clone(), out["info"]["y"].clone()
    for _ in range(600):
        out = core.step(controller(out["observation"]))
    assert (start > 5).all() and (out["info"]["cte"].abs() < 2.0).all(), out["info"]["cte"]
    travel = torch.atan2(out["info"]["y"] - y0, out["info"]["x"] - x0)
    assert (torch.rad2deg(wrap_angle(travel.double() - math.atan2(-1.0, -1.0))).abs() < 10).all(), travel
    assert ((out["info"]["x"] - x0) ** 2 + (out["info"]["y"] - y0) ** 2 > 50**2).all()  # it swam, not drifted


def test_a_non_cyclic_route_stays_on_its_last_waypoint():
    task = WaypointsTask(1, WaypointsConfig(waypoints=[[10.0, 0.0], [10.0, 10.0]], radius=1.0, cyclic=False))
    task.reset(torch.ones(1, dtype=torch.bool), torch.Generator())
    for point in ([10.0, 0.0], [10.0, 10.0], [10.0, 10.0]):
        task.target_heading(torch.tensor([[*point, 0.0]], dtype=torch.float64))
    assert task.current.tolist() == [1] and task.reached.tolist() == [3]


def test_line_starts_cycle_the_pose_table_over_the_batch():
    poses = [[0.0, -6.0, 0.0], [-6.0, 8.0, 90.0], [3.0, 3.0, -45.0]]
    task = LineTask(4, LineConfig(init_poses=poses))
    start = task.reset(torch.ones(4, dtype=torch.bool), torch.Generator())
    expect = torch.tensor([poses[0], poses[1], poses[2], poses[0]], dtype=torch.float64)
    expect[:, 2] = torch.deg2rad(expect[:, 2])
    torch.testing.assert_close(start, expect)


def test_the_target_counts_as_reached_at_exactly_the_threshold():
    task = YawTask(3, YawConfig(threshold_deg=10.0, terminate_on_speed=False))
    edge = math.radians(10.0)
    done = task.terminated(torch.tensor([edge, -edge, edge * 1.001], dtype=torch.float64), torch.zeros(3))
    assert done.tolist() == [True, True, False]


def test_per_fish_yaw_targets_cycle_over_the_batch():
    task = YawTask(4, YawConfig(targets_deg=[10.0, 20.0, 30.0]))
    torch.testing.assert_close(
        task.theta_star, torch.deg2rad(torch.tensor([10.0, 20.0, 30.0, 10.0], dtype=torch.float64))
    )


def test_moving_yaw_targets_are_redrawn_in_range_and_seeded():
    """retarget_prob: theta* moves at random steps, stays in init_range_deg, repeats with the seed,
    and comes back to target_deg at a reset; the reset call itself never moves it."""
    cfg = YawConfig(retarget_prob=0.25, init_range_deg=[-90.0, 90.0], target_deg=0.0)

    def targets(seed: int) -> torch.Tensor:
        task = YawTask(64, cfg)
        everyone = torch.ones(64, dtype=torch.bool)
        task.reset(everyone, torch.Generator().manual_seed(seed))
        assert task.target_heading(torch.zeros(64, 3), everyone).abs().max() == 0
        return torch.stack([task.target_heading(torch.zeros(64, 3)).clone() for _ in range(40)])

    run = targets(0)
    changes = (run.diff(dim=0) != 0).double().mean()
    assert 0.15 < changes < 0.35  # ~retarget_prob of the fish each step
    assert run.abs().max() <= math.pi / 2 and (run != 0).any(dim=0).all()
    torch.testing.assert_close(run, targets(0))
    assert not torch.equal(run, targets(1))
    fixed = YawTask(4, YawConfig())
    fixed.reset(torch.ones(4, dtype=torch.bool), torch.Generator().manual_seed(0))
    assert all(fixed.target_heading(torch.zeros(4, 3)).abs().max() == 0 for _ in range(20))


def test_moving_targets_reach_the_env_and_reset_per_fish():
    core = make_core(task={"name": "yaw", "retarget_prob": 1.0}, env={"num_envs": 3, "t_total": 5.0})
    core.reset()
    first = core.step(torch.zeros(3, 2))["info"]["theta_target"].clone()
    second = core.step(torch.zeros(3, 2))["info"]["theta_target"]
    assert (first != 0).all() and (first != second).all()
    out = core.reset(torch.tensor([True, False, False]))["info"]["theta_target"]
    assert out[0] == 0 and out[1] == second[1]


def test_a_speed_command_asks_each_episode_to_hold_or_go_and_only_go_episodes_move_their_target():
    """task.speed_command: v* per fish from {hold, go} at each reset (seeded, about go_prob of them),
    the rest keep targets.speed; with hold_retargets off only go fish redraw theta*."""
    from fishrl.config import SpeedCommand

    command = SpeedCommand(enabled=True, hold=0.0, go=1.5, go_prob=0.5)
    task = YawTask(200, YawConfig(retarget_prob=0.5, terminate_on_speed=False, speed_command=command))
    everyone = torch.ones(200, dtype=torch.bool)
    task.reset(everyone, torch.Generator().manual_seed(0))
    v = task.speed_target.clone()
    assert set(v.tolist()) == {0.0, 1.5} and 0.35 < (v == 1.5).double().mean() < 0.65
    first = task.target_heading(torch.zeros(200, 3), everyone).clone()
    moved = torch.zeros(200, dtype=torch.bool)
    for _ in range(10):
        moved |= task.target_heading(torch.zeros(200, 3)) != first
    assert not moved[v == 0.0].any() and moved[v == 1.5].all()
    task.reset(everyone, torch.Generator().manual_seed(1))
    assert not torch.equal(task.speed_target, v)  # drawn again at each reset

    command = dataclasses.replace(command, hold_retargets=True)
    both = YawTask(200, YawConfig(retarget_prob=0.5, terminate_on_speed=False, speed_command=command))
    both.reset(everyone, torch.Generator().manual_seed(0))
    hold = both.speed_target == 0.0
    assert (both.target_heading(torch.zeros(200, 3)) != first)[hold].any()
    off = YawTask(8, YawConfig(retarget_prob=0.5))
    off.reset(torch.ones(8, dtype=torch.bool), torch.Generator().manual_seed(0))
    assert (off.speed_target == off.targets.speed).all()  # disabled: the paper's v* for all


def test_the_env_observes_and_rewards_each_fishs_own_commanded_speed():
    command = {"enabled": True, "hold": 0.0, "go": 2.0, "go_prob": 0.5}
    task = {"name": "yaw", "terminate_on_speed": False, "speed_command": command}
    reward = {"Q": [2.0, 0.05, 0.0, 2.0]}
    core = make_core(obs={"mode": "state"}, task=task, reward=reward, env={"num_envs": 16, "seed": 0})
    first = core.reset()["observation"][:, 5]
    v = core.task.speed_target.float()
    assert (v == 0).any() and (v == 2).any()
    torch.testing.assert_close(first, v)
    out = core.step(torch.full((16, 2), 10.0))
    torch.testing.assert_close(out["observation"][:, 5], v)
    speed = core.out.speed.double()
    expected = -core.reward.cfg.eta * 2.0 * (v.double() - speed) ** 2
    torch.testing.assert_close(out["info"]["reward_speed"].double(), expected, rtol=1e-5, atol=1e-12)


def test_every_task_and_suite_is_registered_once_where_it_is_defined():
    """A task is its schema and its class, a suite its schema and its function, each
    added to a registry by a decorator; conf/ names exactly the registered ones."""
    from pathlib import Path

    import yaml

    from fishrl.config import SUITE_SCHEMAS, TASK_NAMES, TASK_SCHEMAS
    from fishrl.eval.suites import SUITES
    from fishrl.registry import Registry
    from fishrl.tasks import TASKS

    conf = Path(__file__).resolve().parents[1] / "conf"
    task_files = {yaml.safe_load(f.read_text())["name"] for f in (conf / "task").glob("*.yaml")}
    suite_files = {yaml.safe_load(f.read_text())["suite"] for f in (conf / "eval").glob("*.yaml")}
    assert set(TASKS) == set(TASK_SCHEMAS) == set(TASK_NAMES) == task_files == {"yaw", "waypoints", "line"}
    assert set(SUITES) == set(SUITE_SCHEMAS) == suite_files
    assert all(TASKS[name].name == name == TASK_SCHEMAS[name].kind for name in TASKS)
    assert all(SUITE_SCHEMAS[name].kind == name for name in SUITES)

    table: Registry[int] = Registry("thing.name", "thing=a|b")
    table.add("a")(1)
    with pytest.raises(ValueError, match="registered twice"):
        table.add("a")(2)
    with pytest.raises(ConfigError, match=r"thing.name = 'c' is unknown; choose one of \['a'\] \(thing=a\|b\)"):
        table.lookup("c")

    class Thing:
        kind = ""

    stamped: Registry[type] = Registry("thing.kind", stamp="kind")
    assert stamped.add("b")(Thing) is Thing and Thing.kind == "b"  # the name, written once in the decorator


def test_each_task_says_what_a_world_view_draws_of_it():
    """The env's render() and the evaluation videos draw a task's waypoints or line from one place."""
    square = make_task({"name": "waypoints", "waypoints": [[1.0, 2.0], [3.0, 4.0]]}, 2).overlay()
    assert square["line"] is None and square["waypoints"].tolist() == [[1.0, 2.0], [3.0, 4.0]]
    line = make_task({"name": "line", "g": [1.0, -1.0, 0.5]}, 2).overlay()
    assert line == {"waypoints": None, "line": (1.0, -1.0, 0.5)}
    assert make_task({"name": "yaw"}, 2).overlay() == {"waypoints": None, "line": None}
