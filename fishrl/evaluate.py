"""Evaluation suites (SPEC "Tasks and what the paper reports"), for learned and classical policies.

A policy is any callable `(TensorDict of observations) -> (B, 2) actions`; `policy_from_checkpoint`
and `baseline_policy` make one. Every suite runs all its cases in one batch.

- `yaw_grid` (Figs 8-9): from theta = 0 to every target in (-180, 180] deg at 10 deg steps, 60 s.
- `yaw_manoeuvre` (Fig 7): from (0, 0, -178 deg) to theta* = 0.
- `waypoints` (Fig 10A), `line` (Fig 10B): the yaw policy with a moving theta*.
- `robustness`: the yaw grid on fish whose parameters are scaled (beyond the paper).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from tensordict import TensorDict
from torchrl.envs.utils import step_mdp

from fishrl.agents.checkpoint import check_policy_fits
from fishrl.config import STATE_EXTRA_FIELDS, VECTOR_FIELDS, ObsConfig, StrokeControllerConfig, TrainConfig, obs_of
from fishrl.errors import ConfigError
from fishrl.tasks import task_config

Policy = Callable[[TensorDict], torch.Tensor]


@dataclass
class Rollout:
    """Per-step records of a batched evaluation: arrays `(T + 1, B)` from t = 0."""

    t: np.ndarray
    frames: dict[str, np.ndarray]

    @property
    def faulted(self) -> np.ndarray:
        """`(B,)`: whether each fish's physics failed (non-finite or exploding state) at any step.
        The env puts such a fish back at rest at heading 0, which is the default target, so
        what follows the fault is not the policy's doing: a faulted case is scored as failed."""
        return self._faults().any(axis=0)

    def _faults(self) -> np.ndarray:
        """`(T + 1, B)` physics faults; none where the rollout recorded none (one built by hand)."""
        any_frame = next(iter(self.frames.values()))
        return self.frames.get("physics_fault", np.zeros(any_frame.shape)).astype(bool)

    def first_fault(self) -> np.ndarray:
        """`(B,)`: the row of each fish's first physics fault (T + 1 where it has none)."""
        fault = self._faults()
        return np.where(fault.any(axis=0), fault.argmax(axis=0), len(self.t))

    def table(self, case_names: list[str]) -> pd.DataFrame:
        """Long format: one row per (case, time)."""
        parts = []
        for b, name in enumerate(case_names):
            d = {"case": name, "t": self.t}
            d.update({k: v[:, b] for k, v in self.frames.items()})
            parts.append(pd.DataFrame(d))
        return pd.concat(parts, ignore_index=True)


def run_policy(env, policy: Policy, n_steps: int) -> Rollout:
    """Roll `policy` for `n_steps` action steps on `env`, the TorchRL env training collects from
    (without its training transforms; no auto-reset: episodes run to their end).

    Row k holds the state at t_k, the input applied from t_k on (as in `fishrl-simulate`'s CSV; the
    last row repeats the last input) and the reward received on arriving at t_k.
    """
    td = env.reset()
    if hasattr(policy, "reset"):
        policy.reset()
    keys = ["x", "y", "theta", "theta_error", "theta_target"]
    keys += [k for k in ("cte", "waypoint", "waypoints_reached") if ("info", k) in td.keys(True)]
    frames: dict[str, list] = {k: [] for k in [*keys, "psi1", "psi2", "reward", "physics_fault"]}
    actions = []
    psi1, psi2 = ((VECTOR_FIELDS + STATE_EXTRA_FIELDS).index(k) for k in ("psi1", "psi2"))  # in `state`

    def record(td: TensorDict, reward: np.ndarray) -> None:
        for k in keys:
            frames[k].append(td["info", k].double().numpy())
        frames["psi1"].append(td["state"][:, psi1].double().numpy())
        frames["psi2"].append(td["state"][:, psi2].double().numpy())
        frames["reward"].append(reward)
        frames["physics_fault"].append(td["info", "physics_fault"].numpy().astype(np.float64))

    record(td, np.zeros(env.batch_size.numel()))
    for _ in range(n_steps):
        with torch.no_grad():
            action = policy(td)
        actions.append(action.double().numpy())
        td = env.step(td.set("action", action))
        record(td["next"], td["next", "reward"].squeeze(-1).double().numpy())
        td = step_mdp(td)
    u = np.stack(actions + actions[-1:]) if actions else np.zeros((1, env.batch_size.numel(), 2))
    frames = {k: np.stack(v) for k, v in frames.items()}
    frames.update(u1=u[..., 0], u2=u[..., 1])
    return Rollout(np.arange(n_steps + 1) * env.t_a, frames)


def settling_metrics(t: np.ndarray, err_deg: np.ndarray, threshold_deg: float = 10.0) -> dict:
    """Settling time = first time |theta_e| <= threshold; steady-state error = theta_e after it."""
    inside = np.abs(err_deg) <= threshold_deg
    if not inside.any():
        return {
            "settled": False,
            "settling_time_s": math.nan,
            "sse_mean_deg": math.nan,
            "sse_min_deg": math.nan,
            "sse_max_deg": math.nan,
            "sse_abs_max_deg": math.nan,
        }
    k = int(np.argmax(inside))
    after = err_deg[k:]
    return {
        "settled": True,
        "settling_time_s": float(t[k]),
        "sse_mean_deg": float(after.mean()),
        "sse_min_deg": float(after.min()),
        "sse_max_deg": float(after.max()),
        "sse_abs_max_deg": float(np.abs(after).max()),
    }


def grid_targets_deg(step: float = 10.0, offset: float = 0.0) -> np.ndarray:
    """Targets in (-180, 180] at `step` deg: -170, ..., 180; shifted by `offset` (5: -175, ..., 175)."""
    grid = np.arange(-180.0 + step, 180.0 + 1e-9, step) + offset
    return np.sort(180.0 - np.mod(180.0 - grid, 360.0))


def _observation(policy: Policy, obs: str | ObsConfig) -> ObsConfig | dict:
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


def _suite_rollout(
    policy: Policy, obs_mode: str | ObsConfig, fish, sim, task: dict, n: int, duration_s: float
) -> Rollout:
    """An `n`-fish env for `task`, the policy checked against its specs, rolled for `duration_s`."""
    from fishrl.envs.factory import make_env

    obs = _observation(policy, obs_mode)
    env = make_env(fish=fish, sim=sim, obs=obs, task=task, env={"num_envs": n, "t_total": duration_s})
    if getattr(policy, "spec", None) is not None:
        check_policy_fits(policy.spec, env, getattr(policy, "path", ""))
    return run_policy(env, policy, int(round(duration_s / env.t_a)))


def _yaw_task(threshold_deg: float, **extra) -> dict:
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
    task = _yaw_task(threshold_deg, init_theta_deg=[0.0], targets_deg=[float(t) for t in targets])
    roll = _suite_rollout(policy, obs_mode, fish, sim, task, len(targets), duration_s)
    return pd.DataFrame(_grid_rows(roll, targets, threshold_deg, hold_window_s)), roll


def _grid_rows(roll: Rollout, targets, threshold_deg: float, hold_window_s: float) -> list[dict]:
    """One yaw-grid row per fish of `roll` (fish b turned to targets[b])."""
    err = np.degrees(roll.frames["theta_error"])
    last = roll.t >= roll.t[-1] - hold_window_s - 1e-9
    faulted = roll.faulted
    rows = []
    for b, target in enumerate(targets):
        if faulted[b]:  # failed, whatever the heading after the reset: no settling, errors unbounded
            nan = np.full_like(err[:, b], np.nan)
            rows.append({"target_deg": float(target), **settling_metrics(roll.t, nan, threshold_deg), **FAILED_GRID})
            continue
        rows.append(
            {
                "target_deg": float(target),
                **settling_metrics(roll.t, err[:, b], threshold_deg),
                "mean_abs_error_deg": float(np.abs(err[:, b]).mean()),
                "last_abs_max_deg": float(np.abs(err[last, b]).max()),
                "held_5deg_last": bool(np.abs(err[last, b]).max() <= 5.0),  # settled is not held
                "faulted": False,
            }
        )
    return rows


# A faulted case's errors: infinite, so every mean, maximum and count over a table reads it as failed
# (NaN would be skipped by pandas' mean and max and hide it).
FAILED_GRID = {"mean_abs_error_deg": math.inf, "last_abs_max_deg": math.inf, "held_5deg_last": False, "faulted": True}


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
    from fishrl.config import FishParams
    from fishrl.physics.params import stack_params

    base = fish or FishParams()
    groups = {"+".join(params): list(params) for params in (groups or [["J_z", "K_M"]])}
    targets = grid_targets_deg(step_deg)
    cases = [(name, float(f)) for name in groups for f in factors]
    fishes = [base.replace(**{p: getattr(base, p) * f for p in groups[name]}) for name, f in cases]
    table = stack_params([f for f in fishes for _ in targets], torch.float64)
    task = _yaw_task(threshold_deg, init_theta_deg=[0.0], targets_deg=[float(t) for t in targets] * len(cases))
    roll = _suite_rollout(policy, obs_mode, table, sim, task, len(table), duration_s)
    rows = _grid_rows(roll, list(targets) * len(cases), threshold_deg, hold_window_s)
    for i, row in enumerate(rows):
        row["group"], row["factor"] = cases[i // len(targets)]
    columns = ["group", "factor", *[k for k in rows[0] if k not in ("group", "factor")]]
    return pd.DataFrame(rows)[columns], roll


def robustness_summary(table: pd.DataFrame) -> pd.DataFrame:
    """A robustness table in one row per (group, factor): `yaw_grid_summary` of its targets."""
    rows = [
        {"group": group, "factor": factor, **yaw_grid_summary(part)}
        for (group, factor), part in table.groupby(["group", "factor"], sort=False)
    ]
    return pd.DataFrame(rows)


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
    task = _yaw_task(threshold_deg, init_theta_deg=[start_deg], target_deg=target_deg)
    roll = _suite_rollout(policy, obs_mode, fish, sim, task, 1, duration_s)
    err = np.degrees(roll.frames["theta_error"][:, 0])
    faulted = bool(roll.faulted[0])
    if faulted:
        err = np.full_like(err, np.nan)
    row = {"start_deg": start_deg, "target_deg": target_deg, **settling_metrics(roll.t, err, threshold_deg)}
    return pd.DataFrame([{**row, "faulted": faulted}]), roll


def waypoints(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 600.0,
    task: dict | None = None,
) -> tuple[pd.DataFrame, Rollout]:
    """Fig 10A: time to each waypoint (visited cyclically) from the origin."""
    task_cfg = task_config({"name": "waypoints", **(task or {})})
    roll = _suite_rollout(policy, obs_mode, fish, sim, task_cfg, 1, duration_s)
    reached = roll.frames["waypoints_reached"][: roll.first_fault()[0], 0]  # a fault ends the route
    reached = reached if len(reached) else np.zeros(1)
    points = np.asarray(task_cfg.waypoints, dtype=float)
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


def line(
    policy: Policy,
    obs_mode: str | ObsConfig = "state",
    fish=None,
    sim=None,
    duration_s: float = 300.0,
    task: dict | None = None,
) -> tuple[pd.DataFrame, Rollout]:
    """Fig 10B: several initial poses; final and mean |CTE| (the mean over the second half)."""
    task_cfg = task_config({"name": "line", **(task or {})})
    poses = task_cfg.init_poses
    roll = _suite_rollout(policy, obs_mode, fish, sim, task_cfg, len(poses), duration_s)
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


SUITES = {
    "yaw_grid": yaw_grid,
    "yaw_manoeuvre": yaw_manoeuvre,
    "waypoints": waypoints,
    "line": line,
    "robustness": robustness,
}


def yaw_grid_summary(table: pd.DataFrame) -> dict[str, float]:
    """A yaw_grid table in a few numbers: abs(theta_e) averaged over all targets and the whole run,
    targets settled, median settling time, median swing after settling (max abs(theta_e)),
    targets whose mean steady-state error is within 5 deg, and targets held within 5 deg over
    the last window (`last_abs_max_deg`; tables from before it existed have no such column)."""
    settled = table[table.settled.astype(bool)]
    extra = {}
    if "last_abs_max_deg" in table:
        extra["held_5deg_last"] = float((table.last_abs_max_deg <= 5.0).sum())
        extra["median_last_abs_max_deg"] = float(table.last_abs_max_deg.median())
        extra["mean_last_abs_max_deg"] = float(table.last_abs_max_deg.mean())
    return {
        "mean_abs_error_deg": float(table.mean_abs_error_deg.mean()),
        "settled": float(len(settled)),
        "median_settling_s": float(settled.settling_time_s.median()) if len(settled) else math.nan,
        "median_swing_deg": float(settled.sse_abs_max_deg.median()) if len(settled) else math.nan,
        "sse_within_5deg": float((settled.sse_mean_deg.abs() <= 5.0).sum()),
        **extra,
        **({"faulted": float(table.faulted.astype(bool).sum())} if "faulted" in table else {}),
    }


def validate_policy(actor, cfg: TrainConfig) -> dict[str, float]:
    """Training's validation with the actor (no exploration noise), on the run's own observation
    (`cfg.obs`: its image size, scale and outline): the yaw grid (`yaw_grid_summary`), or with
    `validation.suite=paths` the validation square and line starts (`paths_summary`)."""
    val, obs = cfg.validation, cfg.obs
    policy = actor_policy(actor)
    summary: dict[str, float] = {}
    if val.suite in ("paths", "agent"):
        task = {"name": "waypoints", "waypoints": val.waypoints, "init_poses": val.waypoint_starts}
        n = len(val.waypoint_starts)
        route = _suite_rollout(policy, obs, cfg.fish, cfg.sim, task, n, val.waypoints_duration_s)
        lines, _ = line(policy, obs, cfg.fish, cfg.sim, val.line_duration_s, task={"init_poses": val.line_poses})
        last_sound = np.maximum(route.first_fault() - 1, 0)  # a fault ends that start's route
        visits = route.frames["waypoints_reached"][last_sound, np.arange(n)]
        summary = paths_summary(visits, lines, len(val.waypoints))
        if val.suite == "paths":
            return summary
    table, _ = yaw_grid(
        policy,
        obs_mode=obs,
        fish=cfg.fish,
        sim=cfg.sim,
        duration_s=val.duration_s,
        step_deg=val.step_deg,
        threshold_deg=cfg.task.threshold_deg,
        offset_deg=val.offset_deg,
    )
    return {**yaw_grid_summary(table), **summary}


def paths_summary(visits, lines: pd.DataFrame, n_points: int) -> dict[str, float]:
    """Waypoints visited in order by each start's fish (`visits`, laps counted on) and the line
    table in a few numbers: visits up to one lap averaged over the starts, the fewest, and the
    line's final |CTE| at its worst start and on average."""
    visits = np.asarray(visits, dtype=float)
    final = lines["final_abs_cte_cm"]  # inf where a fault ended the start
    return {
        "waypoints_visited": float(np.minimum(visits, n_points).mean()),
        "waypoints_fewest": float(visits.min()),
        "waypoints_total": float(n_points),
        "line_worst_final_cte_cm": float(final.max()),
        "line_mean_final_cte_cm": float(final.mean()),
    }


def validation_score(summary: dict[str, float], score: str = "mean_abs_error") -> float:
    """Higher is better.

    Yaw grid, `score="mean_abs_error"`: minus abs(theta_e) averaged over the grid's targets and
    time, one number for reaching and holding. Counting targets settled would not do: a fish that
    just keeps turning crosses every target's band within 60 s, and its mean steady-state error
    averages out near 0; its average abs(theta_e) (~90 deg) gives it away. `score="hold"`: minus
    the largest abs(theta_e) of each target's last 30 s, averaged over targets: a fish that has
    not reached a target by then, or swings about it, scores its worst error there.

    Paths: the waypoints visited in order up to one lap, averaged over the starts (so one more
    waypoint from every start beats any line result, and 4 is the target), plus 1 - worst final
    |CTE| / 10 cm (0 at 10 cm or worse).

    Agent (a summary with both the grid's and the paths' keys): three parts in [0, 1], summed: the
    hold, 1 - the grid's `mean_last_abs_max_deg` / 20 deg (0 at 20 deg or worse); the waypoints
    visited in order over their number; and the line part above. Each part counts alike, so a
    policy that holds but does not swim to the waypoints loses as much as one that swims but swings.
    """
    if "waypoints_visited" in summary and "mean_last_abs_max_deg" in summary:
        hold = 1.0 - min(summary["mean_last_abs_max_deg"], 20.0) / 20.0
        visits = summary["waypoints_visited"] / summary["waypoints_total"]
        line_part = 1.0 - min(summary["line_worst_final_cte_cm"], 10.0) / 10.0
        return hold + visits + line_part
    if "waypoints_visited" in summary:
        line_part = 1.0 - min(summary["line_worst_final_cte_cm"], 10.0) / 10.0
        return summary["waypoints_visited"] + line_part
    if score == "hold":
        return -summary.get("mean_last_abs_max_deg", math.inf)  # a summary from before the key: the worst
    return -summary["mean_abs_error_deg"]


def baseline_policy(cfg: StrokeControllerConfig | None = None, **kwargs) -> Policy:
    """The classical heading controller as a `Policy` (gains from `cfg`, or keyword arguments)."""
    import dataclasses

    from fishrl.controllers import StrokeHeadingController

    controller = StrokeHeadingController(**{**(dataclasses.asdict(cfg) if cfg else {}), **kwargs})

    def policy(td: TensorDict) -> torch.Tensor:
        return controller(td["observation"])

    policy.reset = controller.reset
    return policy


def actor_policy(actor) -> Policy:
    """The actor module (TorchRL TensorDictModule) as a `Policy`, without writing into the caller's TensorDict."""

    device = next(actor.parameters()).device  # the env's tensors are on the CPU

    def policy(td: TensorDict) -> torch.Tensor:
        return actor(td.clone(False).to(device))["action"].cpu()

    return policy


def policy_from_checkpoint(path) -> tuple[Policy, str]:
    """A deterministic policy from `policy.pt` (or a run directory), loaded once, and the obs mode it
    needs; the policy carries its `spec`, which every suite checks against its env's specs."""
    from pathlib import Path

    from fishrl.agents.checkpoint import load_policy

    path = Path(path)
    if path.is_dir():
        path = path / "checkpoints" / "policy.pt"
    actor, spec, _ = load_policy(path)
    policy = actor_policy(actor)
    policy.spec, policy.path = spec, path
    return policy, spec.obs_mode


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
    with `render`, also `<suite>.gif` and `<suite>.mp4`: world views of its first four cases."""
    from pathlib import Path

    from fishrl.runs import to_json

    if suite not in SUITES:
        raise ConfigError(f"eval.suite = {suite!r} is unknown; choose one of {sorted(SUITES)}.")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table, roll = SUITES[suite](policy, obs_mode=obs_mode, fish=fish, sim=sim, **kwargs)
    table.to_csv(out_dir / f"{suite}.csv", index=False)
    names = case_names(suite, table, roll)
    traj = roll.table(names)
    traj.to_csv(out_dir / f"{suite}_trajectories.csv", index=False)
    table.to_parquet(out_dir / f"{suite}.parquet", engine="pyarrow")
    traj.to_parquet(out_dir / f"{suite}_trajectories.parquet", engine="pyarrow")
    if render:
        write_world_videos(suite, roll, names, out_dir / suite, kwargs.get("task"))
    if suite == "robustness":
        robustness_summary(table).to_csv(out_dir / "robustness_summary.csv", index=False)
    meta = {"suite": suite, "policy": label, "obs_mode": obs_mode, "kwargs": kwargs}
    (out_dir / "eval_meta.json").write_text(to_json(meta, indent=2))
    return table


def write_world_videos(suite: str, roll: Rollout, names: list[str], stem, task: dict | None = None) -> list:
    """`<stem>.gif` and `<stem>.mp4` of the suite's first cases (world view: path, body, heading,
    target, waypoints or line)."""
    from fishrl.render.animation import rollout_frames, write_video

    waypoints = line = None
    if suite == "waypoints":
        waypoints = np.asarray(task_config({"name": "waypoints", **(task or {})}).waypoints, dtype=float)
    if suite == "line":
        line = tuple(task_config({"name": "line", **(task or {})}).g)
    frames = rollout_frames(roll.frames, roll.t, names, waypoints=waypoints, line=line)
    return [write_video(frames, f"{stem}{ext}") for ext in (".gif", ".mp4")]


def case_names(suite: str, table: pd.DataFrame, roll: Rollout) -> list[str]:
    n = next(iter(roll.frames.values())).shape[1]
    if suite == "yaw_grid":
        return [f"{t:g}" for t in table.target_deg]
    if suite == "robustness":
        return [f"{r.group} x{r.factor:g} {r.target_deg:g}" for r in table.itertuples()]
    if suite == "line":
        return [f"({r.x0:g},{r.y0:g},{r.theta0_deg:g})" for r in table.itertuples()]
    return [str(i) for i in range(n)]
