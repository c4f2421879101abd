"""`fishrl-report SWEEP_DIR`: a Hydra multirun folder -> one pandas table and a comparison plot.

Each job folder contributes one row: its overrides (one column per key), its status (complete,
failed with the error, running/killed) and its results (`final_metrics.json` of a training job, or
the summary of an evaluation job). Rows that differ only in `seed` are aggregated to mean +- std.

    fishrl-report multirun/train/<time> [--metric train/episode_reward] [--wide]

Prints a compact table by default (configuration, n, the yaw-grid numbers as mean +- std over
seeds, and the frames and seconds to the first validation that met the targets, over the seeds
that met them); `--wide` prints every job and every aggregated column. Both are in report*.csv.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fishrl.errors import ConfigError
from fishrl.run.folder import read_status

if TYPE_CHECKING:
    import pandas as pd

# pandas (~0.5 s to import) is imported where it is used, so `fishrl-report --help` answers at once

SEED_KEYS = ("seed",)
COMPACT = {  # column of the aggregated table -> its name in the compact one
    "validation_best/mean_abs_error_deg": "val avg |theta_e| (deg)",
    "validation_best/settled": "val settled",
    "validation_best/held_5deg_last": "val held 5 deg",
    "validation_best/median_swing_deg": "val swing (deg)",
    "eval/settled": "settled",
    "eval/settling_time_median_s": "median settling (s)",
    "eval/sse_abs_mean_deg": "avg |SSE| (deg)",
    "wall_s": "wall (s)",
}
TO_TARGET = {  # time to target (card.json's time_to_target), over the seeds that met the targets
    "time_to_target/frames": "frames to target",
    "time_to_target/wall_s": "s to target",
}


def _overrides(job: Path) -> dict[str, str]:
    path = job / ".hydra" / "overrides.yaml"
    if not path.exists():
        return {}
    import yaml

    items = yaml.safe_load(path.read_text()) or []
    out = {}
    for item in items:
        key, _, value = str(item).lstrip("+~").partition("=")
        out[key] = value
    return out


def _eval_summary(job: Path) -> dict[str, float]:
    import pandas as pd

    meta_path = job / "eval_meta.json"
    if not meta_path.exists():
        return {}
    meta = json.loads(meta_path.read_text())
    table = pd.read_csv(job / f"{meta['suite']}.csv")
    out: dict[str, float] = {}
    if meta["suite"] == "yaw_grid":
        out = {
            "eval/settled": float(table.settled.sum()),
            "eval/settling_time_median_s": table.settling_time_s.median(),
            "eval/sse_abs_mean_deg": table.sse_mean_deg.abs().mean(),
        }
    elif meta["suite"] == "yaw_manoeuvre":
        out = {"eval/settling_time_s": float(table.settling_time_s.iloc[0])}
    elif meta["suite"] == "waypoints":
        out = {"eval/waypoints_reached": float(len(table))}
    elif meta["suite"] == "line":
        out = {"eval/final_abs_cte_max_cm": table.final_abs_cte_cm.max()}
    return out


def collect(sweep_dir: str | Path) -> pd.DataFrame:
    """One row per job folder under `sweep_dir` (folders holding `.hydra/`)."""
    import pandas as pd

    sweep_dir = Path(sweep_dir)
    rows = []
    for hydra_dir in sorted(sweep_dir.rglob(".hydra")):
        job = hydra_dir.parent
        status = read_status(job)
        row: dict[str, Any] = {"job": str(job.relative_to(sweep_dir))}
        try:
            row.update(_overrides(job))
        except Exception as err:  # noqa: BLE001 - a torn or crafted overrides.yaml: this row says so
            row["error"] = f"unreadable .hydra/overrides.yaml ({type(err).__name__})"
        row.update(status=status.get("status", "unknown"), error=row.get("error") or status.get("error", ""))
        final = job / "final_metrics.json"
        try:
            results = json.loads(final.read_text()) if final.exists() else {}
            results = results if isinstance(results, dict) else {}
        except (OSError, ValueError, UnicodeDecodeError) as err:  # torn or crafted: this row says so
            results, row["error"] = {}, row["error"] or f"unreadable final_metrics.json ({type(err).__name__})"
        if results:
            for k, v in results.items():
                if isinstance(v, dict):  # validation_best -> validation_best/mean_abs_error_deg, ...
                    row.update({f"{k}/{kk}": vv for kk, vv in v.items() if isinstance(vv, (int, float))})
                elif isinstance(v, (int, float)):
                    row[k] = v
        try:
            row.update(_eval_summary(job))
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as err:  # one bad job, not the report
            row["error"] = row["error"] or f"unreadable evaluation result ({type(err).__name__}: {err})"
        rows.append(row)
    if not rows:
        raise FileNotFoundError(f"{sweep_dir} holds no Hydra job folders (.hydra/); is it a multirun directory?")
    return pd.DataFrame(rows)


def aggregate(jobs: pd.DataFrame) -> pd.DataFrame:
    """Mean, std and count over seeds of every numeric column, per setting (complete jobs only)."""
    import pandas as pd

    done = jobs[jobs.status == "complete"]
    settings = [
        c
        for c in jobs.columns
        if c not in ("job", "status", "error") and c not in SEED_KEYS and not pd.api.types.is_numeric_dtype(jobs[c])
    ]
    numeric = [c for c in done.columns if pd.api.types.is_numeric_dtype(done[c])]
    if done.empty or not numeric:
        return pd.DataFrame()
    if not settings:
        settings = ["_all"]
        done = done.assign(_all="all")
    grouped = done.groupby(settings, dropna=False)[numeric]
    out = grouped.agg(["mean", "std", "count"])
    out.columns = [f"{a}:{b}" for a, b in out.columns]
    return out.reset_index()


def compact(summary: pd.DataFrame) -> pd.DataFrame:
    """One row per configuration: its settings in one string, n (seeds), then "mean +- std" of the
    yaw-grid numbers (`COMPACT`) that the sweep has."""
    import pandas as pd

    if summary.empty:
        return summary
    settings = [c for c in summary.columns if ":" not in c]
    counts = summary[[c for c in summary.columns if c.endswith(":count")]]
    out = pd.DataFrame(
        {
            "configuration": summary[settings].apply(
                lambda row: " ".join(f"{k}={v}" for k, v in row.items() if k != "_all") or "all", axis=1
            ),
            "n": counts.max(axis=1).astype(int),
        }
    )
    for column, name in COMPACT.items():
        if f"{column}:mean" in summary:
            mean, std = summary[f"{column}:mean"], summary[f"{column}:std"].fillna(0.0)
            out[name] = [f"{m:.1f} +- {s:.1f}" for m, s in zip(mean, std)]
    for column, name in TO_TARGET.items():  # "mean +- std (met/n)"; "- (0/n)" where no seed met them
        if f"{column}:mean" in summary:
            mean, std = summary[f"{column}:mean"], summary[f"{column}:std"].fillna(0.0)
            met = summary[f"{column}:count"].astype(int)
            out[name] = [
                f"{m:.0f} +- {s:.0f} ({k}/{n})" if k else f"- (0/{n})" for m, s, k, n in zip(mean, std, met, out["n"])
            ]
    return out


def plot(summary: pd.DataFrame, metric: str, path: Path) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if summary.empty or f"{metric}:mean" not in summary:
        return None
    label_cols = [c for c in summary.columns if ":" not in c]
    labels = summary[label_cols].astype(str).apply(lambda row: " ".join(f"{k}={v}" for k, v in row.items()), axis=1)
    fig, ax = plt.subplots(figsize=(max(5, 1.2 * len(summary)), 4))
    ax.bar(range(len(summary)), summary[f"{metric}:mean"], yerr=summary[f"{metric}:std"].fillna(0), capsize=4)
    ax.set_xticks(range(len(summary)), labels, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel(f"{metric} (mean +- std over seeds)")
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")  # the whole y label and the tick labels
    plt.close(fig)
    return path


def report(sweep_dir: str | Path, metric: str | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    sweep_dir = Path(sweep_dir)
    jobs = collect(sweep_dir)
    summary = aggregate(jobs)
    if metric is not None and not summary.empty and f"{metric}:mean" not in summary:  # before any file is written
        known = sorted(c.removesuffix(":mean") for c in summary.columns if c.endswith(":mean"))
        raise ConfigError(f"--metric {metric!r} is none of the sweep's metrics: {', '.join(known)}.")
    jobs.to_csv(sweep_dir / "report_jobs.csv", index=False)
    summary.to_csv(sweep_dir / "report.csv", index=False)
    if metric is None:
        for candidate in ("eval/settled", "train/episode_reward", "frames"):
            if f"{candidate}:mean" in summary:
                metric = candidate
                break
    if metric:
        plot(summary, metric, sweep_dir / "report.png")
    return jobs, summary


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir")
    parser.add_argument("--metric", default=None, help="column to plot (default: eval/settled or train/episode_reward)")
    parser.add_argument("--wide", action="store_true", help="every job and every aggregated column")
    args = parser.parse_args(argv)
    import pandas as pd

    try:
        jobs, summary = report(args.sweep_dir, args.metric)
    except (ConfigError, FileNotFoundError) as err:
        parser.exit(2, f"Error: {err}\n")
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        if args.wide:
            print(jobs[[c for c in jobs.columns if c != "error" or jobs[c].astype(bool).any()]].to_string(index=False))
            print()
            print(summary.to_string(index=False) if not summary.empty else "no complete jobs")
        else:
            print(compact(summary).to_string(index=False) if not summary.empty else "no complete jobs")
    failed = int((jobs.status == "failed").sum())
    print(
        f"\n{len(jobs)} jobs: {int((jobs.status == 'complete').sum())} complete, {failed} failed; "
        f"written: {Path(args.sweep_dir) / 'report.csv'}"
    )


if __name__ == "__main__":
    main()
