"""The evaluation suites, each one batch of fish (SPEC "Tasks and what the paper reports"):

- `yaw_grid` (Figs 8-9): from theta = 0 to every target in (-180, 180] deg at 10 deg steps, 60 s.
- `yaw_manoeuvre` (Fig 7): from (0, 0, -178 deg) to theta* = 0.
- `waypoints` (Fig 10A), `line` (Fig 10B): the yaw policy with a moving theta*.
- `robustness`: the yaw grid on fish whose parameters are scaled (beyond the paper).

`evaluate` runs one and writes its tables, trajectories and (optionally) world-view videos.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable
from typing import TypeVar

import numpy as np
import pandas as pd
import torch

from fishrl.agents.checkpoint import check_policy_fits
from fishrl.config import FishParams, LineConfig, ObsConfig, TaskConfig, WaypointsConfig, obs_of
from fishrl.eval.metrics import grid_rows, grid_targets_deg, robustness_summary, settling_metrics
from fishrl.eval.rollout import Policy, Rollout, run_policy
from fishrl.registry import Registry
from fishrl.tasks import make_task, task_config

log = logging.getLogger(__name__)
T = TypeVar("T", WaypointsConfig, LineConfig)


@dataclasses.dataclass(frozen=True)
class Suite:
    """A suite as `evaluate` runs it: its rollout (`run`: the table and the trajectories) and what it
    owns beside them, so no other code asks a suite's name."""

    run: Callable[..., tuple[pd.DataFrame, Rollout]]
    case: str | None = None
    """A case's name from its table row (`str.format` of the row's columns); None: its index."""
    title: str = "{}"
    """A case's title in the videos, from its name."""
    path_task: type | None = None
    """The path task schema whose waypoints or line the videos draw (None: the yaw suites')."""
    summary: Callable[[pd.DataFrame], pd.DataFrame] | None = None
    """A table of the table, written as `<suite>_summary.csv`."""
    figure: str | None = None
    """The `fishrl.figures` function fishrl-eval draws one policy's result with, beside its tables."""

    def case_names(self, table: pd.DataFrame, roll: Rollout) -> list[str]:
        if self.case is None:
            return [str(i) for i in range(next(iter(roll.frames.values())).shape[1])]
        return [self.case.format(**row._asdict()) for row in table.itertuples(index=False)]


SUITES: Registry[Suite] = Registry("eval.suite", "eval=yaw_grid|...")  # each registered below its rollout


def observation_for(policy: Policy, obs: str | ObsConfig) -> ObsConfig | dict:
    """The env's `obs` group for `policy`: a training run's own `ObsConfig` as it is (validation sees
    the very images training does), or an obs key ('pixels', 'state+temperatures') with the image
    size, rho, filler and outline a checkpoint records (a policy trained at obs.size=64 obs.rho=2.5
    is shown such images)."""
    if isinstance(obs, ObsConfig):
        return obs
    group = obs_of(obs)
    spec = getattr(policy, "spec", None)
    if spec is not None and spec.image_size is not None:
        group["size"] = spec.image_size
        group.update(spec.render or {})
    return group


def suite_rollout(
    policy: Policy, obs_mode: str | ObsConfig, fish, sim, task: dict | TaskConfig, n: int, duration_s: float
) -> Rollout:
    """An `n`-fish env for `task`, the policy checked against its specs, rolled for `duration_s`."""
    from fishrl.envs.factory import make_env

    obs = observation_for(policy, obs_mode)
    task = commanded(task, getattr(policy, "speed_command", None))
    env = make_env(fish=fish, sim=sim, obs=obs, task=task, env={"num_envs": n, "t_total": duration_s})
    spec = getattr(policy, "spec", None)
    if spec is not None:
        check_policy_fits(spec, env, getattr(policy, "path", None) or "")
    return run_policy(env, policy, int(round(duration_s / env.t_a)))


def commanded(task: dict | TaskConfig, command: dict | None) -> dict | TaskConfig:
    """`task` with v* = the policy's commanded speed, when it was trained on commanded speeds: its
    `hold` on a yaw task (turn and hold), its `go` on a path task (swim and steer)."""
    if command is None:
        return task
    name = task["name"] if isinstance(task, dict) else task.name
    speed = float(command["hold"] if name == "yaw" else command["go"])
    if isinstance(task, dict):
        return {**task, "targets": {**dict(task.get("targets") or {}), "speed": speed}}
    return dataclasses.replace(task, targets=dataclasses.replace(task.targets, speed=speed))


def path_task(cls: type[T], task: dict | None) -> T:
    """A path suite's task config (`WaypointsConfig` or `LineConfig`) from its `eval.task` overrides."""
    cfg = task_config({"name": "waypoints" if cls is WaypointsConfig else "line", **(task or {})})
    assert isinstance(cfg, cls)
    return cfg


def yaw_task(threshold_deg: float, **extra) -> dict:
    return {
        "name": "yaw",
        "terminate_on_target": False,
        "terminate_on_speed": False,
        "threshold_deg": threshold_deg,
        **extra,
    }


def yaw_grid(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 60.0,
    step_deg: float = 10.0,
    threshold_deg: float = 10.0,
    offset_deg: float = 0.0,
    hold_window_s: float = 30.0,
) -> tuple[pd.DataFrame, Rollout]:
    """Figs 8-9: one row per target (target_deg, settled, settling_time_s, sse_*,
    mean_abs_error_deg: abs(theta_e) averaged over the whole run, reaching and holding in one number,
    and last_abs_max_deg: the largest abs(theta_e) in the last `hold_window_s` seconds, the paper's
    "within +-5 deg" when it is <= 5).

    `offset_deg` shifts the grid (training's validation uses 5 deg, between the test targets).
    """
    targets = grid_targets_deg(step_deg, offset_deg)
    task = yaw_task(threshold_deg, init_theta_deg=[0.0], targets_deg=[float(t) for t in targets])
    roll = suite_rollout(policy, obs_mode, fish, sim, task, len(targets), duration_s)
    return pd.DataFrame(grid_rows(roll, targets, threshold_deg, hold_window_s)), roll


SUITES.add("yaw_grid")(Suite(yaw_grid, case="{target_deg:g}", title="target {} deg"))


def robustness(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 60.0,
    step_deg: float = 10.0,
    threshold_deg: float = 10.0,
    hold_window_s: float = 30.0,
    factors=(0.5, 1.0, 2.0),
    groups=None,
) -> tuple[pd.DataFrame, Rollout]:
    """The yaw grid on scaled fish: one row per (group, factor, target); `groups` are lists of
    parameters scaled together, named "J_z+K_M". Every case is one fish of one batch, its own row
    of the parameter table (`fish` with each parameter of the group times the factor)."""
    from fishrl.physics.params import stack_params

    base = fish or FishParams()
    groups = {"+".join(params): list(params) for params in (groups or [["J_z", "K_M"]])}
    targets = grid_targets_deg(step_deg)
    cases = [(name, float(f)) for name in groups for f in factors]
    fishes = [base.replace(**{p: getattr(base, p) * f for p in groups[name]}) for name, f in cases]
    table = stack_params([f for f in fishes for _ in targets], torch.float64)
    task = yaw_task(threshold_deg, init_theta_deg=[0.0], targets_deg=[float(t) for t in targets] * len(cases))
    roll = suite_rollout(policy, obs_mode, table, sim, task, len(table), duration_s)
    rows = grid_rows(roll, list(targets) * len(cases), threshold_deg, hold_window_s)
    for i, row in enumerate(rows):
        row["group"], row["factor"] = cases[i // len(targets)]
    columns = ["group", "factor", *[k for k in rows[0] if k not in ("group", "factor")]]
    return pd.DataFrame(rows)[columns], roll


SUITES.add("robustness")(
    Suite(robustness, case="{group} x{factor:g} {target_deg:g}", summary=robustness_summary, figure="fig_robustness")
)


def yaw_manoeuvre(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 60.0,
    start_deg: float = -178.0,
    target_deg: float = 0.0,
    threshold_deg: float = 10.0,
) -> tuple[pd.DataFrame, Rollout]:
    """Fig 7: one fish from (0, 0, start_deg) to target_deg."""
    task = yaw_task(threshold_deg, init_theta_deg=[start_deg], target_deg=target_deg)
    roll = suite_rollout(policy, obs_mode, fish, sim, task, 1, duration_s)
    err = np.degrees(roll.frames["theta_error"][:, 0])
    faulted = bool(roll.faulted[0])
    if faulted:
        err = np.full_like(err, np.nan)
    row = {"start_deg": start_deg, "target_deg": target_deg, **settling_metrics(roll.t, err, threshold_deg)}
    return pd.DataFrame([{**row, "faulted": faulted}]), roll


SUITES.add("yaw_manoeuvre")(Suite(yaw_manoeuvre))


def waypoints(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 600.0,
    task: dict | None = None,
) -> tuple[pd.DataFrame, Rollout]:
    """Fig 10A: time to each waypoint (visited cyclically) from the origin."""
    task_cfg = path_task(WaypointsConfig, task)
    roll = suite_rollout(policy, obs_mode, fish, sim, task_cfg, 1, duration_s)
    reached = roll.frames["waypoints_reached"][: roll.first_fault()[0], 0]  # a fault ends the route
    reached = reached if len(reached) else np.zeros(1)
    points = np.asarray(task_cfg.waypoints, dtype=np.float64)
    rows = []
    for k in range(int(reached.max())):
        w = k % len(points)
        rows.append(
            {
                "visit": k + 1,
                "waypoint": w + 1,
                "x_w": points[w, 0],
                "y_w": points[w, 1],
                "time_s": float(roll.t[int(np.argmax(reached >= k + 1))]),
            }
        )
    return pd.DataFrame(rows, columns=["visit", "waypoint", "x_w", "y_w", "time_s"]), roll


SUITES.add("waypoints")(Suite(waypoints, path_task=WaypointsConfig))


def line(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 300.0,
    task: dict | None = None,
) -> tuple[pd.DataFrame, Rollout]:
    """Fig 10B: several initial poses; final and mean |CTE| (the mean over the second half)."""
    task_cfg = path_task(LineConfig, task)
    poses = task_cfg.init_poses
    roll = suite_rollout(policy, obs_mode, fish, sim, task_cfg, len(poses), duration_s)
    cte = roll.frames["cte"]
    half = len(roll.t) // 2
    faulted = roll.faulted
    rows = [
        {
            "x0": p[0],
            "y0": p[1],
            "theta0_deg": p[2],
            "initial_abs_cte_cm": float(abs(cte[0, b])),
            "final_abs_cte_cm": math.inf if faulted[b] else float(abs(cte[-1, b])),
            "mean_abs_cte_cm": math.inf if faulted[b] else float(np.abs(cte[half:, b]).mean()),
            "faulted": bool(faulted[b]),
        }
        for b, p in enumerate(poses)
    ]
    return pd.DataFrame(rows), roll


SUITES.add("line")(Suite(line, case="({x0:g},{y0:g},{theta0_deg:g})", title="start {}", path_task=LineConfig))


def evaluate(
    suite: str,
    policy: Policy,
    obs_mode: str | ObsConfig,
    out_dir,
    label: str,
    fish=None,
    sim=None,
    render: bool = False,
    **kwargs,
) -> pd.DataFrame:
    """Run one suite and write `<suite>.csv`, its trajectories and `eval_meta.json` into `out_dir`;
    with `render`, also `<suite>.gif` and `<suite>.mp4`: world views of four cases spread over it."""
    from pathlib import Path

    from fishrl.run.files import to_json

    parts = SUITES.lookup(suite)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table, roll = parts.run(policy, obs_mode=obs_mode, fish=fish, sim=sim, **kwargs)
    table.to_csv(out_dir / f"{suite}.csv", index=False)
    names = parts.case_names(table, roll)
    traj = roll.table(names)
    traj.to_csv(out_dir / f"{suite}_trajectories.csv", index=False)
    table.to_parquet(out_dir / f"{suite}.parquet", engine="pyarrow")
    traj.to_parquet(out_dir / f"{suite}_trajectories.parquet", engine="pyarrow")
    if render:
        write_world_videos(parts, roll, names, out_dir / suite, kwargs.get("task"))
    else:  # an earlier evaluation's videos would sit beside these tables as if they showed them
        for stale in (out_dir / f"{suite}.gif", out_dir / f"{suite}.mp4"):
            if stale.exists():
                stale.unlink()
                log.warning("removed %s: it showed the earlier evaluation in this folder, not this one", stale)
    if parts.summary is not None:
        parts.summary(table).to_csv(out_dir / f"{suite}_summary.csv", index=False)
    checkpoint = getattr(policy, "path", None)  # which file was evaluated (policy.pt or policy_best.pt)
    meta: dict = {"suite": suite, "policy": label, "checkpoint": str(checkpoint) if checkpoint else None}
    fish_used = dataclasses.asdict(fish) if isinstance(fish, FishParams) else None  # None: a per-fish table
    meta.update(obs_mode=obs_mode, fish=fish_used)
    meta["kwargs"] = kwargs
    (out_dir / "eval_meta.json").write_text(to_json(meta, indent=2))
    return table


def write_world_videos(parts: Suite, roll: Rollout, names: list[str], stem, task: dict | None = None) -> list:
    """`<stem>.gif` and `<stem>.mp4` of four of the suite's cases spread over it (world view: path,
    body, heading, target, waypoints or line; `rollout_frames`)."""
    from fishrl.render.animation import rollout_frames, write_video

    schema = parts.path_task
    overlay = make_task(path_task(schema, task), 1).overlay() if schema else {"waypoints": None, "line": None}
    frames = rollout_frames(roll.frames, roll.t, [parts.title.format(n) for n in names], **overlay)
    return [write_video(frames, f"{stem}{ext}") for ext in (".gif", ".mp4")]
