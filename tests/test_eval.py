"""Evaluation: the suites, the baseline, fishrl-eval's folders and labels, figures from a small
results folder (training's validation: test_validation.py)."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import forkcli
import numpy as np
import pandas as pd
import pytest
import torch
from conftest import compose_config
from tensordict import TensorDict

from fishrl.agents import CheckpointError
from fishrl.errors import ConfigError, RunFileError
from fishrl.eval.metrics import grid_targets_deg, settling_metrics, validation_score, yaw_grid_summary
from fishrl.eval.policies import baseline_policy
from fishrl.eval.suites import line, waypoints, yaw_grid, yaw_manoeuvre
from fishrl.eval_cli import run_eval
from fishrl.figures import make_figures

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
BIN = Path(sys.executable).parent


def eval_cfg(*overrides: str):
    return compose_config("evaluate", *overrides)


def test_grid_targets():
    t = grid_targets_deg()
    assert len(t) == 36 and t[0] == -170 and t[-1] == 180
    shifted = grid_targets_deg(offset=5.0)  # training's validation grid: between the test targets
    assert len(shifted) == 36 and shifted[0] == -175 and shifted[-1] == 175
    assert not set(shifted) & set(t) and np.all(np.diff(shifted) == 10)


def test_the_yaw_grid_summary_counts_targets_held_within_5_deg_over_the_last_window():

    table = pd.DataFrame(
        {
            "mean_abs_error_deg": [2.0, 4.0, 9.0],
            "settled": [True, True, False],
            "settling_time_s": [3.0, 5.0, math.nan],
            "sse_abs_max_deg": [6.0, 8.0, math.nan],
            "sse_mean_deg": [1.0, -6.0, math.nan],
            "last_abs_max_deg": [5.0, 7.0, 40.0],
        }
    )
    assert yaw_grid_summary(table) == pytest.approx(
        {
            "mean_abs_error_deg": 5.0,
            "settled": 2.0,
            "median_settling_s": 4.0,
            "median_swing_deg": 7.0,
            "sse_within_5deg": 1.0,
            "held_5deg_last": 1.0,  # 5.0 counts, 7.0 does not
            "median_last_abs_max_deg": 7.0,
            "mean_last_abs_max_deg": 52.0 / 3,
        }
    )


def test_the_manoeuvre_lasts_60_s_and_records_the_inputs_the_policy_gave():
    """Fig 7's default length, and u1 / u2 in the trajectories are the policy's own two inputs."""
    from fishrl.eval.suites import yaw_manoeuvre

    table, roll = yaw_manoeuvre(lambda td: torch.tensor([[-7.0, 3.0]]))
    assert roll.t[-1] == 60.0 and len(roll.t) == 121 and len(table) == 1
    assert np.all(roll.frames["u1"] == -7.0) and np.all(roll.frames["u2"] == 3.0)


def test_settling_metrics():
    t = np.arange(6) * 0.5
    m = settling_metrics(t, np.array([50.0, 20.0, 9.0, -4.0, 6.0, 2.0]))
    assert m["settled"] and m["settling_time_s"] == 1.0
    assert m["sse_min_deg"] == -4.0 and m["sse_max_deg"] == 9.0 and m["sse_mean_deg"] == pytest.approx(13 / 4)
    assert not settling_metrics(t, np.full(6, 30.0))["settled"]


def test_baseline_settles_every_target_of_the_grid():
    table, roll = yaw_grid(baseline_policy())
    assert list(table.columns)[:6] == [
        "target_deg",
        "settled",
        "settling_time_s",
        "sse_mean_deg",
        "sse_min_deg",
        "sse_max_deg",
    ]
    assert table.settled.all() and (table.settling_time_s < 20).all()
    big = table[table.target_deg.abs() >= 150].settling_time_s.mean()
    small = table[(table.target_deg.abs() <= 40) & (table.target_deg.abs() >= 20)].settling_time_s.mean()
    assert big > small  # settling time grows with the turn, as in Fig 8
    assert roll.frames["theta"].shape == (121, 36)


@pytest.mark.parametrize("suite", ["yaw_grid", "yaw_manoeuvre", "waypoints", "line"])
def test_fishrl_eval_baseline_writes_tables(tmp_path, suite):
    overrides = ["policy=baseline", f"eval={suite}"]
    if suite == "waypoints":
        overrides += ["controller=stroke_fast", "eval.duration_s=200"]
    if suite == "line":
        overrides += ["controller=stroke_fast", "eval.duration_s=100"]
    table = run_eval(eval_cfg(*overrides), tmp_path)
    assert (tmp_path / f"{suite}.csv").exists() and (tmp_path / f"{suite}_trajectories.csv").exists()
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / f"{suite}.csv"), table, check_dtype=False)  # no index column
    assert json.loads((tmp_path / "eval_meta.json").read_text())["suite"] == suite
    if suite == "yaw_manoeuvre":
        assert table.settled.iloc[0] and table.settling_time_s.iloc[0] < 20
    if suite == "waypoints":  # visits counted from 1, cycling over the route, in time order
        assert len(table) >= 2 and table.visit.tolist() == list(range(1, len(table) + 1))
        assert table.waypoint.tolist() == [(k % 4) + 1 for k in range(len(table))]
        assert table.time_s.is_monotonic_increasing
    if suite == "line":
        assert (table.final_abs_cte_cm < table.initial_abs_cte_cm).all()
        # the line is the x axis: |CTE| is |y| of the trajectories, at the end and over the second half
        runs = [r for _, r in pd.read_csv(tmp_path / "line_trajectories.csv").groupby("case", sort=False)]
        np.testing.assert_allclose(table.final_abs_cte_cm, [r.y.abs().iloc[-1] for r in runs], atol=1e-4)
        half = [r.y.abs().iloc[len(r) // 2 :].mean() for r in runs]
        np.testing.assert_allclose(table.mean_abs_cte_cm, half, atol=1e-4)


@pytest.mark.slow
def test_robustness_cases_are_the_yaw_grid_on_each_scaled_fish(tmp_path):
    """eval=robustness: each (group, factor) block of the one-batch table equals the plain yaw
    grid run on that scaled fish alone (so fish, factor and target line up), x1 is the nominal
    fish's grid, scaling changes the result, and the summary has one row per case."""
    from fishrl.config import FishParams

    short = ["eval.duration_s=20", "eval.step_deg=60", "eval.hold_window_s=10"]
    over = ["policy=baseline", "eval=robustness", *short, "eval.factors=[0.5,1.0,2.0]"]
    over += ["eval.groups=[[J_z,K_M],[C_th]]"]
    table = run_eval(eval_cfg(*over), tmp_path)
    assert (tmp_path / "robustness.png").exists() and len(table) == 2 * 3 * 6
    summary = pd.read_csv(tmp_path / "robustness_summary.csv")
    cases = [[g, f] for g in ("J_z+K_M", "C_th") for f in (0.5, 1.0, 2.0)]
    assert summary[["group", "factor"]].values.tolist() == cases
    policy, nominal = baseline_policy(), FishParams()
    metrics = ["settled", "settling_time_s", "sse_mean_deg", "mean_abs_error_deg", "last_abs_max_deg"]
    for group, factor, fish in [
        ("J_z+K_M", 2.0, nominal.replace(J_z=2 * nominal.J_z, K_M=2 * nominal.K_M)),
        ("C_th", 0.5, nominal.replace(C_th=0.5 * nominal.C_th)),
        ("C_th", 1.0, nominal),
    ]:
        alone, _ = yaw_grid(policy, fish=fish, duration_s=20, step_deg=60, hold_window_s=10)
        block = table[(table.group == group) & (table.factor == factor)].reset_index(drop=True)
        pd.testing.assert_frame_equal(block[["target_deg", *metrics]], alone[["target_deg", *metrics]], rtol=1e-9)
    nominal_block = table[table.factor == 1.0].mean_abs_error_deg.to_numpy()
    assert not np.allclose(table[table.factor == 2.0].mean_abs_error_deg.to_numpy(), nominal_block)

    make_figures([tmp_path], tmp_path / "figures")  # robustness.md: the values of the table above
    assert not (tmp_path / "figures" / "paper_comparison.md").exists()  # none of the paper's suites
    md = (tmp_path / "figures" / "robustness.md").read_text()
    block = table[(table.group == "C_th") & (table.factor == 2.0)]
    held = int((block.last_abs_max_deg <= 5).sum())
    assert f"| C_th | x2 | {block.mean_abs_error_deg.mean():.1f} / {held:.1f} |" in md, md


def test_eval_refuses_missing_or_mismatched_checkpoints(tmp_path):
    with pytest.raises(CheckpointError, match="does not exist"):
        run_eval(eval_cfg(f"policy={tmp_path / 'missing.pt'}"), tmp_path)
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="corrupt or partial"):
        run_eval(eval_cfg(f"policy={bad}"), tmp_path)


def test_label_card_names_a_policy_from_its_runs_card_and_refuses_a_run_without_one(tmp_path):
    """label=card (one fishrl-eval multirun over many runs, as reproduce.sh does): the label says
    the experiment, the observation where the name does not, the reward, the ending and the seed;
    a run without a readable card is refused, naming the file, before the policy is loaded."""
    from fishrl.run.card import card_label

    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    card = {"experiment": "debug", "obs": "pixels", "reward": "paper", "terminate_on_target": True, "seed": 3}
    (run / "card.json").write_text(json.dumps(card))
    assert card_label(run) == "debug_pixels_paper_term_seed3"
    (run / "card.json").write_text(json.dumps(card | {"obs": "state", "terminate_on_target": False}))
    assert card_label(run) == "debug_paper_hold_seed3"
    (run / "card.json").write_text(json.dumps(card | {"experiment": "fast_yaw_pixels"}))
    assert card_label(run) == "fast_yaw_pixels_paper_term_seed3"
    for algorithm, label in (("td3", "debug_td3_paper_hold_seed3"), ("ddpg", "debug_paper_hold_seed3")):
        (run / "card.json").write_text(
            json.dumps(card | {"obs": "state", "terminate_on_target": False, "algorithm": algorithm})
        )
        assert card_label(run) == label  # TD3's seeds are never pooled with DDPG's
    (run / "card.json").unlink()
    (run / "checkpoints" / "policy.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(RunFileError, match=r"label=card reads the run's .*card\.json.*label=<name>"):
        run_eval(eval_cfg(f"policy={run / 'checkpoints' / 'policy.pt'}", "label=card"), tmp_path)
    run_eval(eval_cfg("policy=baseline", "label=card", "eval=yaw_manoeuvre", "eval.duration_s=2"), tmp_path)
    assert json.loads((tmp_path / "eval_meta.json").read_text())["policy"] == "baseline"


def _fake_results(root: Path) -> list[Path]:
    """A small results folder per suite, as fishrl-eval writes them, for the figure tests."""
    dirs = []
    for suite in ("yaw_grid", "yaw_manoeuvre", "waypoints", "line"):
        d = root / suite
        overrides = ["policy=baseline", f"eval={suite}", "eval.duration_s=30"]
        if suite == "yaw_grid":
            overrides.append("eval.step_deg=60")
        run_eval(eval_cfg(*overrides), d)
        dirs.append(d)
    return dirs


@pytest.mark.slow
def test_figures_from_a_small_results_folder(tmp_path):
    written = make_figures(_fake_results(tmp_path / "res"), tmp_path / "figs")
    names = {p.name for p in written}
    for stem in (
        "fig7_yaw_manoeuvre",
        "fig8_settling_time",
        "fig9_steady_state_error",
        "fig10a_waypoints",
        "fig10b_line",
    ):
        assert f"{stem}.png" in names and f"{stem}.pdf" in names
        assert (tmp_path / "figs" / f"{stem}.png").stat().st_size > 10_000
    md = (tmp_path / "figs" / "paper_comparison.md").read_text()
    assert "| Fig 7: time to target from -178 deg (s) | ~13 |" in md and "baseline" in md
    # the numbers are the inputs' numbers: recomputed here from the result folders
    grid = pd.read_csv(tmp_path / "res" / "yaw_grid" / "yaw_grid.csv")
    man = pd.read_csv(tmp_path / "res" / "yaw_manoeuvre" / "yaw_manoeuvre.csv")
    line = pd.read_csv(tmp_path / "res" / "line" / "line.csv")
    rows = {
        r.split(" | ")[0].lstrip("| "): r.split(" | ")[2].rstrip(" |") for r in md.splitlines() if r.startswith("| Fig")
    }
    assert rows["Fig 7: time to target from -178 deg (s)"] == f"{man.settling_time_s.iloc[0]:.1f}"
    # the grid was evaluated for 30 s, and the row says so
    assert rows["Fig 8: targets settled within 30 s"] == f"{int(grid.settled.sum())}"
    assert rows["Fig 9: max abs(mean SSE) over targets (deg)"] == f"{grid.sse_mean_deg.abs().max():.1f}"
    held = int((grid.last_abs_max_deg <= 5).sum())
    assert rows["Fig 9: targets within 5 deg throughout the last 30 s"] == f"{held}"
    assert f"Counts are out of {len(grid)} grid targets" in md
    assert rows["Fig 10B: final abs(CTE), worst start (cm)"] == f"{line.final_abs_cte_cm.max():.1f}"
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "figs" / "tables" / "baseline_yaw_grid.csv"), grid)


def test_the_hold_window_is_the_last_hold_window_s_of_the_run():
    """last_abs_max_deg: the largest error in [t_end - hold_window_s, t_end], edges included."""
    from fishrl.eval.metrics import grid_rows
    from fishrl.eval.rollout import Rollout

    t = np.arange(0.0, 60.5, 0.5)
    err = np.zeros((len(t), 2))
    err[t == 29.5, 0] = np.radians(20.0)  # just before the window: not counted
    err[t == 30.0, 1] = np.radians(7.0)  # its first instant: counted
    rows = grid_rows(Rollout(t, {"theta_error": err}), [0.0, 0.0], threshold_deg=10.0, hold_window_s=30.0)
    assert rows[0]["last_abs_max_deg"] == 0.0
    assert rows[1]["last_abs_max_deg"] == pytest.approx(7.0)


def test_world_videos_draw_the_route_and_line_of_the_suite(tmp_path, monkeypatch):
    """The waypoints / line the world view draws are the task's: the defaults, or the ones given."""
    import fishrl.render.animation as animation
    from fishrl.eval.suites import SUITES, write_world_videos

    seen = []
    monkeypatch.setattr(animation, "rollout_frames", lambda *a, **kw: seen.append(kw) or [])
    monkeypatch.setattr(animation, "write_video", lambda frames, path: path)
    route = [[3.0, 0.0], [3.0, 3.0]]
    for suite, task in (("waypoints", None), ("waypoints", {"waypoints": route}), ("line", {"g": [1.0, -1.0, 2.0]})):
        write_world_videos(SUITES[suite], type("R", (), {"frames": {}, "t": []})(), [], tmp_path / suite, task)
    assert seen[0]["waypoints"].shape == (4, 2) and seen[0]["line"] is None  # the default square
    assert seen[1]["waypoints"].tolist() == route
    assert seen[2]["line"] == (1.0, -1.0, 2.0) and seen[2]["waypoints"] is None


def test_eval_render_writes_a_world_view_gif_and_mp4(tmp_path):
    import cv2
    import imageio.v3 as iio

    run_eval(eval_cfg("policy=baseline", "eval=yaw_manoeuvre", "eval.duration_s=5", "render=true"), tmp_path)
    gif = iio.imread(tmp_path / "yaw_manoeuvre.gif")
    assert gif.shape[0] == 11 and gif.shape[1:3] == (256, 256)  # t = 0, 0.5, ..., 5 s; one case
    assert (gif[..., 1].astype(int) - gif[..., 0]).max() > 100  # the green target arrow
    video = cv2.VideoCapture(str(tmp_path / "yaw_manoeuvre.mp4"))
    frames = 0
    while video.read()[0]:
        frames += 1
    assert frames == 11


def _run(cmd: list[str], cwd: Path, timeout: int = 1800) -> subprocess.CompletedProcess:
    return forkcli.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_seeds_of_one_configuration_are_pooled_with_a_confidence_interval(tmp_path):
    """Labels <config>_seed<k> become one column: mean +- 95 % CI (Student's t) over the seeds."""
    from fishrl.tables import comparison_table, configuration, mean_ci

    assert configuration("yaw_hold_seed3") == "yaw_hold" and configuration("fast_yaw") == "fast_yaw"
    m, ci, n = mean_ci([1.0, 2.0, 3.0])
    assert (m, n) == (2.0, 3) and ci == pytest.approx(4.3027 * 1.0 / math.sqrt(3), rel=1e-4)  # t(0.975, 2 dof)
    base = pd.DataFrame(
        {
            "target_deg": [0.0, 180.0],
            "settled": [True, True],
            "settling_time_s": [1.0, 3.0],
            "sse_mean_deg": [0.5, -1.0],
            "sse_min_deg": [-1.0, -2.0],
            "sse_max_deg": [1.0, 0.0],
            "sse_abs_max_deg": [1.0, 2.0],
            "mean_abs_error_deg": [2.0, 4.0],
            "last_abs_max_deg": [1.0, 6.0],
        }
    )
    res = {"yaw_grid": {}}
    for k, shift in enumerate((0.0, 2.0)):
        t = base.copy()
        t["settling_time_s"] += shift
        res["yaw_grid"][f"hold_seed{k}"] = {"table": t, "dir": tmp_path}
    md = comparison_table(res)
    assert "| quantity | paper | hold |" in md
    at_180 = next(r for r in md.splitlines() if r.startswith("| Fig 8: settling time at 180 deg"))
    assert f"4.0 ± {12.706 * math.sqrt(2.0) / math.sqrt(2):.1f} (n = 2)" in at_180


def test_path_only_results_give_a_fig_10_table_without_the_yaw_rows(tmp_path):
    """paper_comparison.md from waypoint and line results alone (sweeps/path_figures.sh): only the
    Fig 10 rows, and the time of the fourth visit is the result's own."""
    near = "eval.task.waypoints=[[0.5,0.0],[0.6,0.0],[0.7,0.0],[0.8,0.0]]"  # all within 1 cm of the start
    run_eval(eval_cfg("policy=baseline", "eval=waypoints", "eval.duration_s=5", near), tmp_path / "wp")
    run_eval(eval_cfg("policy=baseline", "eval=line", "eval.duration_s=5"), tmp_path / "line")
    make_figures([tmp_path / "wp", tmp_path / "line"], tmp_path / "figs")
    md = (tmp_path / "figs" / "paper_comparison.md").read_text()
    visits = pd.read_csv(tmp_path / "wp" / "waypoints.csv")
    assert len(visits) >= 4
    assert f"| Fig 10A: time to the fourth waypoint (s) | — (600 s shown) | {visits.time_s.iloc[3]:.1f} |" in md
    assert "Fig 8" not in md and "Fig 7" not in md and "Counts are out of" not in md
    # two seeds of one configuration, one without a fourth visit: counted, not averaged in
    for seed, task in ((0, near), (1, "eval.task.waypoints=[[30.0,0.0],[0.6,0.0],[0.7,0.0],[0.8,0.0]]")):
        over = ("policy=baseline", "eval=waypoints", "eval.duration_s=5", task, f"label=p_seed{seed}")
        run_eval(eval_cfg(*over), tmp_path / f"p{seed}")
    make_figures([tmp_path / "p0", tmp_path / "p1"], tmp_path / "pooled")
    md = (tmp_path / "pooled" / "paper_comparison.md").read_text()
    assert f"| {visits.time_s.iloc[3]:.1f} (1 of 2 seeds) |" in md, md


def test_a_pixel_checkpoint_records_how_its_images_were_drawn_and_evaluation_draws_them_so(tmp_path):
    """Trained at obs.rho=2.5 with a longer nose: the checkpoint records rho, the filler and the
    outline, fishrl-eval's env draws the images training saw, and an env that draws others is
    refused with the key to set."""
    from fishrl.agents.checkpoint import CheckpointError, check_policy_fits, save_policy
    from fishrl.agents.networks import make_actor, policy_spec_for
    from fishrl.config import ActorConfig, BodyShape, ObsConfig
    from fishrl.envs.factory import make_env
    from fishrl.eval.policies import policy_from_checkpoint
    from fishrl.eval.suites import observation_for

    trained = ObsConfig(mode="pixels", size=64, rho=2.5, filler="opencv", shape=BodyShape(nose=1.5))
    train_env = make_env(obs=trained)
    spec = policy_spec_for(train_env, ActorConfig())
    path = save_policy(tmp_path / "policy.pt", make_actor(spec), spec)
    policy, obs_mode = policy_from_checkpoint(path)
    assert policy.spec.render == {"rho": 2.5, "filler": "opencv", "shape": dataclasses.asdict(BodyShape(nose=1.5))}
    eval_env = make_env(obs=observation_for(policy, obs_mode))
    assert torch.equal(eval_env.reset()["pixels"], train_env.reset()["pixels"])  # the same fish, the same image
    check_policy_fits(policy.spec, eval_env)
    check_policy_fits(policy.spec, make_env(obs=dataclasses.replace(trained, filler="numba")))  # same outline
    with pytest.raises(CheckpointError, match=r"obs.rho=2.5 but this env draws obs.rho=3.0"):
        check_policy_fits(
            policy.spec, make_env(obs=ObsConfig(mode="pixels", size=64, rho=3.0, shape=BodyShape(nose=1.5)))
        )
    with pytest.raises(CheckpointError, match=r"obs.shape=.*'nose': 1.5.* but this env draws obs.shape=.*'nose': 0.9"):
        check_policy_fits(policy.spec, make_env(obs=ObsConfig(mode="pixels", size=64, rho=2.5)))


def _grid_folder(root: Path, label: str, sse: float) -> Path:
    """A yaw_grid result folder as fishrl-eval writes one, by hand (4 targets, every one settled)."""
    d = root / label
    d.mkdir(parents=True)
    targets = [-90.0, 0.0, 90.0, 180.0]
    table = pd.DataFrame(
        {
            "target_deg": targets,
            "settled": True,
            "settling_time_s": [3.0, 0.0, 3.0, 5.0],
            "sse_mean_deg": sse,
            "sse_min_deg": sse - 2.0,
            "sse_max_deg": sse + 3.0,
            "sse_abs_max_deg": abs(sse) + 3.0,
            "mean_abs_error_deg": 4.0,
            "last_abs_max_deg": abs(sse) + 1.0,
            "held_5deg_last": abs(sse) + 1.0 <= 5.0,
            "faulted": False,
        }
    )
    table.to_csv(d / "yaw_grid.csv", index=False)
    pd.DataFrame({"case": ["0"], "t": [0.0]}).to_csv(d / "yaw_grid_trajectories.csv", index=False)
    (d / "eval_meta.json").write_text(json.dumps({"suite": "yaw_grid", "policy": label}))
    return d


def test_the_paper_figures_show_the_recommended_configuration_and_the_others_get_their_own_panels(tmp_path):
    """With `recommended`, Figs 8-9 draw its seeds and the baseline only, and
    comparison_yaw_grid.png every configuration apart; a recommended name no result has is refused."""
    from fishrl.errors import ConfigError
    from fishrl.figures import paper_view

    dirs = [
        _grid_folder(tmp_path / "res", lb, s)
        for lb, s in [("baseline", 4.0), ("hold_seed0", 0.5), ("hold_seed1", -0.5), ("other", 9.0)]
    ]
    by_label = {lb: {} for lb in ("baseline", "hold_seed0", "hold_seed1", "other")}
    assert set(paper_view(by_label, "hold")) == {"baseline", "hold_seed0", "hold_seed1"}
    assert set(paper_view(by_label, None)) == set(by_label)
    names = {p.name for p in make_figures(dirs, tmp_path / "with", recommended="hold")}
    assert {"fig9_steady_state_error.png", "comparison_yaw_grid.png"} <= names
    assert "comparison_yaw_grid.png" not in {p.name for p in make_figures(dirs, tmp_path / "without")}
    md = (tmp_path / "with" / "paper_comparison.md").read_text()
    assert "other" in md.splitlines()[2].strip("| ").split(" | ")  # its column stays in the table
    with pytest.raises(ConfigError, match="recommended = 'yaw_hold' is none of the results' configurations"):
        make_figures(dirs, tmp_path / "bad", recommended="yaw_hold")
    assert not (tmp_path / "bad").exists()  # refused before anything is written


def test_fig9_marks_mean_the_same_for_one_seed_and_several():
    """The bars are the range of theta_e after settling (lowest and highest over seeds), the
    marker the mean SSE over seeds, the band the worst seed's last-30-s maximum: one meaning."""
    from fishrl.figures import _sse_series

    def table(sse, lo, hi, last):
        return pd.DataFrame(
            {
                "target_deg": [0.0],
                "sse_mean_deg": [sse],
                "sse_min_deg": [lo],
                "sse_max_deg": [hi],
                "last_abs_max_deg": [last],
            }
        ).set_index("target_deg")

    _, centre, (below, above), last = _sse_series([table(1.0, -2.0, 4.0, 3.0)])
    assert (centre.iloc[0], below.iloc[0], above.iloc[0], last.iloc[0]) == (1.0, 3.0, 3.0, 3.0)
    _, centre, (below, above), last = _sse_series([table(1.0, -2.0, 4.0, 3.0), table(3.0, 0.0, 8.0, 9.0)])
    assert (centre.iloc[0], below.iloc[0], above.iloc[0], last.iloc[0]) == (2.0, 4.0, 6.0, 9.0)


class _SpeedRecorder:
    """A policy that records the speed_target it is shown (observation column 5) and does nothing."""

    def __init__(self, speed_command):
        self.speed_command, self.seen = speed_command, []

    def __call__(self, td):
        self.seen.append(td["observation"][:, 5].clone())
        return torch.zeros(td["observation"].shape[0], 2)


def test_a_policy_trained_on_commanded_speeds_is_asked_to_hold_on_yaw_suites_and_to_go_on_paths():
    from fishrl.eval.suites import line, waypoints, yaw_manoeuvre

    for suite, asked in [(yaw_grid, 0.0), (yaw_manoeuvre, 0.0), (waypoints, 1.25), (line, 1.25)]:
        policy = _SpeedRecorder({"hold": 0.0, "go": 1.25})
        suite(policy, duration_s=2.0)
        assert policy.seen and all((seen == asked).all() for seen in policy.seen), suite.__name__
    plain = _SpeedRecorder(None)
    waypoints(plain, duration_s=2.0)
    assert all((seen == 2.0).all() for seen in plain.seen)  # the suite's own v*, as before


def test_the_speed_command_travels_in_the_policy_checkpoint(tmp_path):
    from fishrl.agents.checkpoint import save_policy
    from fishrl.agents.networks import make_actor, policy_spec_for
    from fishrl.config import ActorConfig, obs_of
    from fishrl.envs.factory import make_env
    from fishrl.eval.policies import policy_from_checkpoint

    task = {"name": "yaw", "terminate_on_speed": False, "speed_command": {"enabled": True, "hold": 0.1, "go": 0.6}}
    env = make_env(obs=obs_of("state"), task=task, env={"num_envs": 2})
    spec = policy_spec_for(env, ActorConfig(hidden=[8]))
    assert spec.speed_command == {"hold": 0.1, "go": 0.6}
    save_policy(tmp_path / "policy.pt", make_actor(spec), spec)
    policy, _ = policy_from_checkpoint(tmp_path / "policy.pt")
    assert policy.speed_command == {"hold": 0.1, "go": 0.6}
    plain = policy_spec_for(make_env(obs=obs_of("state"), env={"num_envs": 2}), ActorConfig(hidden=[8]))
    assert plain.speed_command is None


@pytest.mark.slow
def test_a_policy_is_evaluated_on_its_own_fish_unless_asked_and_the_fish_is_recorded(tmp_path):
    """A policy trained with fish=twitchy_damped was evaluated on Table 1's fish without a word,
    and eval_meta.json did not say which fish."""
    from fishrl.train import train

    over = ("experiment=debug", "obs=state", "collector.total_frames=16", "fish=twitchy_damped")
    train(compose_config("train", *over), tmp_path / "run")
    policy = tmp_path / "run" / "checkpoints" / "policy.pt"
    suite = ("eval=yaw_manoeuvre", "eval.duration_s=2")
    with pytest.raises(ConfigError, match=r"was trained on another fish \(fish\.\w+: trained .*other_fish=true"):
        run_eval(eval_cfg(f"policy={policy}", *suite), tmp_path / "table1")
    assert not (tmp_path / "table1").exists()
    run_eval(eval_cfg(f"policy={policy}", *suite, "fish=twitchy_damped"), tmp_path / "own")
    own = json.loads((tmp_path / "own" / "eval_meta.json").read_text())
    trained = torch.load(policy, weights_only=True)["meta"]["fish"]
    assert own["fish"] == trained and own["checkpoint"] == str(policy)
    run_eval(eval_cfg(f"policy={policy}", *suite, "other_fish=true"), tmp_path / "asked")
    assert json.loads((tmp_path / "asked" / "eval_meta.json").read_text())["fish"] != trained


def test_an_evaluation_into_a_folder_with_an_earlier_render_removes_that_render(tmp_path, caplog):
    """The old yaw_manoeuvre.gif/.mp4 (another policy's) stayed beside the new tables."""
    out = tmp_path / "eval"
    out.mkdir()
    for ext in ("gif", "mp4"):
        (out / f"yaw_manoeuvre.{ext}").write_bytes(b"another policy's video")
    (out / "yaw_grid.gif").write_bytes(b"another suite's video")
    with caplog.at_level("WARNING"):
        run_eval(eval_cfg("policy=baseline", "eval=yaw_manoeuvre", "eval.duration_s=2"), out)
    assert not (out / "yaw_manoeuvre.gif").exists() and not (out / "yaw_manoeuvre.mp4").exists()
    assert (out / "yaw_grid.gif").exists() and "showed the earlier evaluation" in caplog.text  # another suite's stays


# ------------------------------------------------------------------ a physics fault is a failure
def _nan_policy(td: TensorDict) -> torch.Tensor:
    """What a policy with NaN weights (or the baseline with v_max = nan) emits."""
    return torch.full((td.batch_size[0], 2), float("nan"))


def test_a_physics_fault_is_never_scored_as_a_settled_manoeuvre():
    table, roll = yaw_manoeuvre(baseline_policy(v_max=float("nan")), duration_s=5.0)
    assert roll.faulted.all()
    row = table.iloc[0]
    assert row.faulted and not row.settled and math.isnan(row.settling_time_s) and math.isnan(row.sse_mean_deg)


def test_a_faulted_grid_target_reads_as_failed_in_the_table_the_summary_and_the_validation_score():
    table, _ = yaw_grid(_nan_policy, duration_s=5.0, step_deg=90.0, hold_window_s=2.0)
    assert table.faulted.all() and not table.settled.any()
    assert np.isinf(table.mean_abs_error_deg).all() and np.isinf(table.last_abs_max_deg).all()
    summary = yaw_grid_summary(table)
    assert summary["faulted"] == len(table) and summary["settled"] == 0 and summary["held_5deg_last"] == 0
    assert validation_score(summary) == -math.inf
    assert validation_score(summary, "hold") == -math.inf


def test_a_faulted_line_start_is_the_worst_and_a_faulted_route_stops_counting_at_the_fault():
    lines, _ = line(_nan_policy, duration_s=5.0)
    assert lines.faulted.all() and np.isinf(lines.final_abs_cte_cm).all()
    route, roll = waypoints(_nan_policy, duration_s=5.0)
    assert roll.faulted.all() and route.empty
