"""Training's validation: how a validation is scored (`eval.metrics.validation_score`: hold,
hold_swing, paths, agent) and what it swims (`eval.validation.validate_policy`: the run's own
observation, every start, the route and the line)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import torch
from conftest import compose_config

from fishrl.config import typed
from fishrl.errors import ConfigError
from fishrl.eval.metrics import yaw_grid_summary


def test_hold_validation_ranks_by_the_last_window_not_the_whole_run():
    """validation.score=hold: the policy whose worst error over each target's last 30 s is lower
    on average wins, though its average over the whole run is worse; the default ranks the other way."""
    from fishrl.eval.metrics import validation_score

    def summary(whole: list[float], last: list[float]) -> dict[str, float]:
        table = pd.DataFrame(
            {"mean_abs_error_deg": whole, "last_abs_max_deg": last, "settled": True, "settling_time_s": 3.0}
            | {"sse_abs_max_deg": 9.0, "sse_mean_deg": 1.0}
        )
        out = yaw_grid_summary(table)
        assert out["mean_last_abs_max_deg"] == pytest.approx(np.mean(last))
        return out

    fast_swinging, slow_holding = summary([5.0, 6.0], [12.0, 2.0]), summary([8.0, 9.0], [3.0, 4.0])
    assert validation_score(slow_holding, "hold") > validation_score(fast_swinging, "hold")
    assert validation_score(fast_swinging) > validation_score(slow_holding)
    assert validation_score(slow_holding, "hold") == pytest.approx(-3.5)
    assert validation_score({"mean_abs_error_deg": 1.0}, "hold") == -math.inf  # a summary from before the key
    # hold_swing: the hold plus the median swing after settling (9 deg here): a tighter hold that
    # overshoots more on its way in loses to a looser one that does not
    assert validation_score(slow_holding, "hold_swing") == pytest.approx(-(3.5 + 9.0))
    overshooting = {**slow_holding, "mean_last_abs_max_deg": 3.0, "median_swing_deg": 11.0}
    assert validation_score(overshooting, "hold") > validation_score(slow_holding, "hold")
    assert validation_score(slow_holding, "hold_swing") > validation_score(overshooting, "hold_swing")
    unsettled = {**slow_holding, "median_swing_deg": math.nan}  # no target settled: the worst
    assert validation_score(unsettled, "hold_swing") == -math.inf


def test_path_validation_ranks_waypoints_first_then_the_line():
    """validation.suite=paths: one more waypoint from every start beats any line result; then the
    worst final CTE; laps beyond one do not count."""
    from fishrl.eval.metrics import paths_summary, validation_score

    def score(visits: list[int], worst_cte: float) -> float:
        lines = pd.DataFrame({"final_abs_cte_cm": [worst_cte / 2, worst_cte]})
        summary = paths_summary(visits, lines, 4)
        assert summary["waypoints_fewest"] == min(visits) and summary["line_worst_final_cte_cm"] == worst_cte
        return validation_score(summary)

    assert score([2, 2], 9.9) > score([1, 1], 0.0)
    assert score([4, 4], 1.0) > score([4, 4], 3.0) > score([3, 3], 0.0)
    assert score([6, 4], 1.0) == score([4, 4], 1.0)
    assert score([4, 2], 0.0) == pytest.approx(score([3, 3], 0.0))
    assert score([0], 50.0) == score([0], 10.0) == 0.0


def test_agent_validation_sums_hold_visits_and_line_and_a_tolerance_lets_the_hold_decide():
    """validation.suite=agent: three parts in [0, 1] summed. With validation.line_tolerance_cm a
    converged line scores alike, so between two policies that swim and converge the one that holds
    tighter wins; without it a millimetre of line outweighs a degree of hold."""
    from fishrl.eval.metrics import validation_score

    def agent(last_deg: float, visited: float, cte: float) -> dict[str, float]:
        return {
            "mean_last_abs_max_deg": last_deg,
            "waypoints_visited": visited,
            "waypoints_total": 4.0,
            "line_worst_final_cte_cm": cte,
        }

    assert validation_score(agent(5.0, 2.0, 4.0)) == pytest.approx(0.75 + 0.5 + 0.6)
    assert validation_score(agent(30.0, 0.0, 12.0)) == 0.0
    tight_hold, tight_line = agent(2.8, 4.0, 0.56), agent(3.24, 4.0, 0.28)  # seed 0's rounds 9 and 2
    assert validation_score(tight_line) > validation_score(tight_hold)
    assert validation_score(tight_hold, "hold", 2.0) > validation_score(tight_line, "hold", 2.0)
    assert validation_score(agent(3.0, 4.0, 6.0), "hold", 2.0) == pytest.approx(0.85 + 1.0 + 0.5)  # (6 - 2) / 8
    assert validation_score(agent(3.0, 4.0, 11.0), "hold", 2.0) == pytest.approx(0.85 + 1.0)
    with pytest.raises(ConfigError, match="validation.line_tolerance_cm = 10.0 must be in"):
        typed(compose_config("train", "validation.line_tolerance_cm=10"), "train")


def test_path_validation_runs_every_start_and_the_line():
    """validate_policy with suite=paths: one fish per start on the validation square, the line's
    starts, and the summary from those rollouts (a still fish visits nothing and stays off the line)."""
    from tensordict.nn import TensorDictModule

    from fishrl.config import ObsConfig, TrainConfig, ValidationConfig, YawConfig
    from fishrl.envs.factory import make_core
    from fishrl.eval.validation import validate_policy

    starts = [[22.0, 0.0, 0.0], [0.0, 0.0, 0.0], [-5.0, 5.0, 180.0]]
    cfg = TrainConfig(
        task=YawConfig(),
        obs=ObsConfig(mode="state"),
        validation=ValidationConfig(
            suite="paths",
            waypoint_starts=starts,
            waypoints_duration_s=2.0,
            line_poses=[[0.0, 3.0, 0.0], [0.0, -6.0, 0.0]],
            line_duration_s=2.0,
        ),
    )
    n_obs = make_core(obs={"mode": "state"}).observe()["observation"].shape[-1]
    linear = torch.nn.Linear(n_obs, 2)
    torch.nn.init.zeros_(linear.weight), torch.nn.init.zeros_(linear.bias)
    still = TensorDictModule(linear, in_keys=["observation"], out_keys=["action"])
    summary = validate_policy(still, cfg.validation, cfg.fish, cfg.sim, cfg.obs, cfg.task)
    # the first start lies within 1 cm of the first waypoint (22.6, 0): one visit, the others none
    assert summary["waypoints_visited"] == pytest.approx(1 / 3) and summary["waypoints_fewest"] == 0
    assert summary["line_worst_final_cte_cm"] == pytest.approx(6.0, abs=0.05)
    assert summary["line_mean_final_cte_cm"] == pytest.approx(4.5, abs=0.05)


def test_path_validation_counts_the_waypoints_reached_by_the_end(monkeypatch):
    """A fish that swims (the classical controller, fast strokes) is scored by the visits it has made
    when the validation ends: the count fishrl-eval's waypoints suite gives for the same route."""
    from fishrl.config import ObsConfig, StrokeControllerConfig, TrainConfig, ValidationConfig, YawConfig
    from fishrl.eval.policies import baseline_policy
    from fishrl.eval.suites import waypoints
    from fishrl.eval.validation import validate_policy

    route = [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]  # fishrl-eval's square
    fast = baseline_policy(StrokeControllerConfig(amplitude=25.0))  # controller=stroke_fast
    # the baseline in the actor's place, where validation looks it up
    monkeypatch.setattr("fishrl.eval.validation.actor_policy", lambda actor, *command: fast)
    val = ValidationConfig(
        suite="paths",
        waypoints=route,
        waypoint_starts=[[0.0, 0.0, 0.0]],
        waypoints_duration_s=200.0,
        line_poses=[[0.0, 1.0, 0.0]],
        line_duration_s=2.0,
    )
    cfg = TrainConfig(task=YawConfig(), obs=ObsConfig(mode="state"), validation=val)
    summary = validate_policy(None, val, cfg.fish, cfg.sim, cfg.obs, cfg.task)
    table, _ = waypoints(fast, task={"waypoints": route, "init_pose": [0.0, 0.0, 0.0]}, duration_s=200.0)
    assert len(table) >= 2  # it does swim from one waypoint to the next
    assert summary["waypoints_visited"] == min(len(table), len(route))


@pytest.mark.slow
def test_a_pixel_policy_is_validated_and_evaluated_on_the_images_it_was_trained_on(tmp_path):
    """Trained at obs.size=64: validation renders the run's own observation and fishrl-eval the
    image size the checkpoint records (both rendered 128-pixel images before: validation fed them
    to the actor, which cropped their corner, and evaluation refused the policy)."""
    from tensordict.nn import TensorDictModule

    from fishrl.agents.checkpoint import CheckpointError, check_policy_fits, save_policy
    from fishrl.agents.networks import make_actor, policy_spec_for
    from fishrl.config import ActorConfig, ObsConfig, TrainConfig, ValidationConfig, YawConfig
    from fishrl.envs.factory import make_env
    from fishrl.eval.policies import policy_from_checkpoint
    from fishrl.eval.suites import evaluate
    from fishrl.eval.validation import validate_policy

    obs = ObsConfig(mode="pixels", size=64, rho=2.5)  # the whole fish in 64 px
    spec = policy_spec_for(make_env(obs=obs), ActorConfig())
    actor = make_actor(spec)
    sizes: set[tuple[int, int]] = set()

    class Watched(torch.nn.Module):  # the actor, noting the image sizes it is shown
        def __init__(self) -> None:
            super().__init__()
            self.net = actor.module

        def forward(self, pixels: torch.Tensor, vector: torch.Tensor) -> torch.Tensor:
            sizes.add(tuple(pixels.shape[-2:]))
            return self.net(pixels, vector)

    watched = TensorDictModule(Watched(), in_keys=actor.in_keys, out_keys=["action"])
    cfg = TrainConfig(task=YawConfig(), obs=obs, validation=ValidationConfig(duration_s=1.0, step_deg=90.0))
    validate_policy(watched, cfg.validation, cfg.fish, cfg.sim, cfg.obs, cfg.task)
    assert sizes == {(64, 64)}
    path = save_policy(tmp_path / "policy.pt", actor, spec)
    policy, obs_mode = policy_from_checkpoint(path)
    table = evaluate("yaw_grid", policy, obs_mode, tmp_path / "eval", "p64", duration_s=1.0, step_deg=90.0)
    assert len(table) == 4
    with pytest.raises(CheckpointError, match=r"image 64\) but this env gives vector 7, image 128; .* obs.size=64"):
        check_policy_fits(spec, make_env(obs=ObsConfig(mode="pixels")))  # anyone else's env: the fix named
