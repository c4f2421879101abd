"""Rollouts and tables in numbers: settling (Figs 8-9), the yaw-grid rows and summary, the paths'
summary and the validation score. numpy and pandas only (no torch): `fishrl-figures` and the sweep
report read these without loading the networks."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from fishrl.eval.rollout import Rollout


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


def grid_rows(roll: Rollout, targets, threshold_deg: float, hold_window_s: float) -> list[dict]:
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


def robustness_summary(table: pd.DataFrame) -> pd.DataFrame:
    """A robustness table in one row per (group, factor): `yaw_grid_summary` of its targets."""
    rows = [
        {"group": group, "factor": factor, **yaw_grid_summary(part)}
        for (group, factor), part in table.groupby(["group", "factor"], sort=False)
    ]
    return pd.DataFrame(rows)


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


HOLD_TARGETS = {"settled": 1.0, "sse_within_5deg": 1.0, "held_5deg_last": 34 / 36, "median_swing_deg": 10.0}
"""The hold targets on a yaw grid: every target settled and its mean steady-state error within 5 deg,
34 of 36 (its share of another grid) held within 5 deg over the last 30 s, median swing <= 10 deg."""
PATH_TARGETS = {"waypoints_fewest": 4.0, "line_worst_final_cte_cm": 2.0}
"""The path targets: every start visits the four waypoints in order; every line start ends within 2 cm."""


def targets_met(summary: dict[str, float], n_targets: int | None = None) -> bool:
    """Whether a validation (or test) summary meets the targets of its suite: the hold targets
    (`HOLD_TARGETS`) where it has a yaw grid of `n_targets` targets (default: the summary's
    `targets`, which training's validation records), the path targets (`PATH_TARGETS`) where it
    has waypoints and a line, both for the agent's suite. A summary with neither meets nothing."""
    checks = []
    if "held_5deg_last" in summary:
        n_targets = int(summary["targets"]) if n_targets is None else n_targets
        counts = ("settled", "sse_within_5deg", "held_5deg_last")
        checks += [summary[k] >= HOLD_TARGETS[k] * n_targets - 1e-9 for k in counts]
        checks.append(summary["median_swing_deg"] <= HOLD_TARGETS["median_swing_deg"])  # NaN: not met
    if "waypoints_fewest" in summary:
        checks.append(summary["waypoints_fewest"] >= PATH_TARGETS["waypoints_fewest"])
        checks.append(summary["line_worst_final_cte_cm"] <= PATH_TARGETS["line_worst_final_cte_cm"])
    return bool(checks) and all(checks)


def validation_score(summary: dict[str, float], score: str = "mean_abs_error", line_tolerance_cm: float = 0.0) -> float:
    """Higher is better.

    Yaw grid, `score="mean_abs_error"`: minus abs(theta_e) averaged over the grid's targets and
    time, one number for reaching and holding. Counting targets settled would not do: a fish that
    just keeps turning crosses every target's band within 60 s, and its mean steady-state error
    averages out near 0; its average abs(theta_e) (~90 deg) gives it away. `score="hold"`: minus
    the largest abs(theta_e) of each target's last 30 s, averaged over targets: a fish that has
    not reached a target by then, or swings about it, scores its worst error there. `score="hold_swing"`:
    that plus the median swing after settling (the largest abs(theta_e) from the first step inside
    the band), both in degrees: the two errors the hold targets bound, so a policy that holds but
    overshoots on its way in does not win on the hold alone.

    Paths: the waypoints visited in order up to one lap, averaged over the starts (so one more
    waypoint from every start beats any line result, and 4 is the target), plus 1 - worst final
    |CTE| / 10 cm (0 at 10 cm or worse). With `line_tolerance_cm` (validation.line_tolerance_cm) a
    worst |CTE| within it counts 1, falling linearly to 0 at 10 cm: a line that has converged
    scores alike, so its last millimetres do not outweigh the hold (0: every millimetre counts).

    Agent (a summary with both the grid's and the paths' keys): three parts in [0, 1], summed: the
    hold, 1 - the grid's `mean_last_abs_max_deg` / 20 deg (0 at 20 deg or worse); the waypoints
    visited in order over their number; and the line part above. Each part counts alike, so a
    policy that holds but does not swim to the waypoints loses as much as one that swims but swings.
    With `score="hold_swing"` the hold part reads the mean of `mean_last_abs_max_deg` and the median
    swing after settling, on the same 20 deg scale: a round that holds but overshoots scores less.
    """
    if "waypoints_visited" in summary:
        tol = line_tolerance_cm
        line_part = 1.0 - min(max(summary["line_worst_final_cte_cm"] - tol, 0.0), 10.0 - tol) / (10.0 - tol)
        if "mean_last_abs_max_deg" not in summary:
            return summary["waypoints_visited"] + line_part
        held = summary["mean_last_abs_max_deg"]
        if score == "hold_swing":  # the two errors the hold targets bound, on the same 20 deg scale
            swing = summary.get("median_swing_deg", math.nan)
            held = (held + swing) / 2.0 if math.isfinite(swing) else 20.0
        hold = 1.0 - min(held, 20.0) / 20.0
        return hold + summary["waypoints_visited"] / summary["waypoints_total"] + line_part
    if score == "hold":
        return -summary.get("mean_last_abs_max_deg", math.inf)  # a summary from before the key: the worst
    if score == "hold_swing":
        swing = summary.get("median_swing_deg", math.nan)  # NaN when no target settled: the worst
        return -(summary.get("mean_last_abs_max_deg", math.inf) + (swing if math.isfinite(swing) else math.inf))
    return -summary["mean_abs_error_deg"]
