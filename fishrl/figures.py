"""`fishrl-figures`: the paper's Figs 7-10 from evaluation results, beside what the paper reports.

    fishrl-figures results=[outputs/eval/yaw_grid/<run>,outputs/eval/yaw_grid/<baseline>] out=docs/figures

Each results folder is one `fishrl-eval` run (it holds `eval_meta.json`); folders of the same suite
from different policies are drawn together. Also writes `paper_comparison.md`.

Long because every figure the results make is here (Figs 7-10, the comparison, robustness and
validation curves), each a short function sharing the loader, the pooling of seeds and the writer.
"""

from __future__ import annotations

import functools
import json
import logging
import math
from collections.abc import Sequence
from pathlib import Path

import hydra
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from omegaconf import DictConfig  # noqa: E402

from fishrl.config.evaluate import EVAL_SUITES  # noqa: E402
from fishrl.errors import ConfigError, RunFileError  # noqa: E402
from fishrl.run.files import atomic_write, atomic_write_text, path_safe  # noqa: E402
from fishrl.tables import comparison_table, configuration, robustness_table  # noqa: E402

log = logging.getLogger(__name__)

# What the paper reports (Section 6 and Figs 7-10), drawn in for comparison.
PAPER = {
    "fig7_time_to_target_s": 13.0,
    "fig8_settling_180_s": 20.0,
    "fig9_sse_bound_deg": 5.0,
}


def load_results(dirs: list[str | Path]) -> dict[str, dict[str, dict]]:
    """{suite: {policy label: {"table", "traj" (DataFrames), "dir", "checkpoint", "duration_s"}}};
    two results of one suite with the same label are refused (never merged)."""
    out: dict[str, dict[str, dict]] = {}
    for d in dirs:
        d = Path(d)
        meta_path = d / "eval_meta.json"
        if not meta_path.exists():
            raise ConfigError(f"{d} is not a fishrl-eval result folder (no eval_meta.json); run fishrl-eval first.")
        try:
            meta = json.loads(meta_path.read_text())
            suite, label = meta["suite"], meta["policy"]
            if suite not in EVAL_SUITES or not isinstance(label, str):
                raise ValueError(f"suite {suite!r} (one of {EVAL_SUITES}) and policy {label!r} (a name)")
            result = {
                "table": pd.read_csv(d / f"{suite}.csv"),
                "traj": pd.read_csv(d / f"{suite}_trajectories.csv"),
                "dir": d,
            }
        except (OSError, ValueError, KeyError, TypeError) as err:  # pandas' parse errors are ValueErrors
            raise RunFileError(
                f"{d} is not a readable fishrl-eval result ({type(err).__name__}: {err}); run fishrl-eval into "
                "it again, or leave it out of results=. Nothing was drawn."
            ) from None
        same = out.setdefault(suite, {}).get(label)
        if same is not None:  # one would silently replace the other in every table and figure
            raise RunFileError(
                f"two {suite} results are labelled {label!r}: {same['dir']} ({same['checkpoint']}) and {d} "
                f"({meta.get('checkpoint')}). Evaluate them with a label each (label=<name>, or label=card, which "
                "names the experiment, algorithm and seed). Nothing was drawn."
            )
        kwargs = meta.get("kwargs") if isinstance(meta.get("kwargs"), dict) else {}
        out[suite][label] = {**result, "checkpoint": meta.get("checkpoint"), "duration_s": kwargs.get("duration_s")}
    return out


def _save(fig, out: Path, name: str, formats=("png", "pdf")) -> list[Path]:
    """The figure as `<name>.<fmt>` in `out`, each written whole or not at all (a full disk left a
    0-byte PNG where the last good one was)."""
    paths = []
    fig.tight_layout()
    try:
        for fmt in formats:
            # no creation date in the PDF: the same inputs give the same bytes (make figures on a clone)
            meta = {"CreationDate": None} if fmt == "pdf" else {}
            save = functools.partial(fig.savefig, format=fmt, dpi=130, bbox_inches="tight", metadata=meta)
            paths.append(atomic_write(out / f"{name}.{fmt}", save))
    finally:
        plt.close(fig)
    return paths


def fig7(results: dict[str, dict], out: Path) -> list[Path]:
    """Four panels per policy: u2, path, tail angle psi2, yaw with the target."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for label, r in results.items():
        tr = r["traj"]
        axes[0, 0].step(tr.t, tr.u2, where="post", label=label, lw=1)
        axes[0, 1].plot(tr.x, tr.y, label=label)
        axes[1, 0].plot(tr.t, np.degrees(tr.psi2), label=label, lw=1)
        axes[1, 1].plot(tr.t, np.degrees(np.unwrap(tr.theta)), label=f"{label}: theta")
    tr = next(iter(results.values()))["traj"]
    axes[1, 1].plot(tr.t, np.degrees(tr.theta_target), "k--", label="theta*")
    axes[1, 1].axvline(PAPER["fig7_time_to_target_s"], color="r", ls=":", label="paper: target reached at 13 s")
    axes[0, 0].set(xlabel="t (s)", ylabel="u2 (V)", title="(A) control input u2")
    axes[0, 1].set(xlabel="x (cm)", ylabel="y (cm)", title="(B) trajectory")
    axes[0, 1].set_aspect("equal", adjustable="datalim")
    axes[1, 0].set(xlabel="t (s)", ylabel="psi2 (deg)", title="(C) tail angle")
    axes[1, 1].set(xlabel="t (s)", ylabel="theta (deg)", title="(D) yaw")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Fig 7: yaw manoeuvre from -178 deg to 0 deg")
    return _save(fig, out, "fig7_yaw_manoeuvre")


def _by_configuration(results: dict[str, dict]) -> dict[str, list[pd.DataFrame]]:
    """{configuration: [each seed's yaw_grid table]} in the order the labels came."""
    groups: dict[str, list[pd.DataFrame]] = {}
    for label, r in results.items():
        groups.setdefault(configuration(label), []).append(r["table"].set_index("target_deg"))
    return groups


def fig8(results: dict[str, dict], out: Path) -> list[Path]:
    """Settling time against target; a configuration with seeds: their mean and min-max band."""
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for i, (name, tables) in enumerate(_by_configuration(results).items()):
        times = pd.concat([t.settling_time_s for t in tables], axis=1)
        targets = times.index.to_numpy()
        label = name if len(tables) == 1 else f"{name} (mean, band: min-max over {len(tables)} seeds)"
        (line,) = ax.plot(targets, times.mean(axis=1), "o-", ms=4, label=label)
        if len(tables) > 1:
            ax.fill_between(targets, times.min(axis=1), times.max(axis=1), color=line.get_color(), alpha=0.2)
        unsettled = times.isna().any(axis=1)
        if unsettled.any():  # in the configuration's colour, each a little higher: none hides another's
            above = np.full(int(unsettled.sum()), 62.0 + 1.5 * i)
            ax.plot(targets[unsettled], above, "x", color=line.get_color(), label=f"{name}: not settled")
    # the paper gives one number, ~20 s at +-180 deg: drawn there only, not as a line across the targets
    ax.plot([-180, 180], [PAPER["fig8_settling_180_s"]] * 2, "k*", ms=11, ls="none", label="paper: ~20 s at +-180 deg")
    ax.set(xlabel="target angle (deg)", ylabel="settling time (s)", title="Fig 8: settling time (|theta_e| <= 10 deg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, out, "fig8_settling_time")


def _sse_series(tables: list[pd.DataFrame]) -> tuple[np.ndarray, pd.Series, tuple, pd.Series | None]:
    """Fig 9's marks for one configuration, the same meaning for one seed or several: targets, the
    mean SSE (averaged over seeds), the range of theta_e after settling (the lowest and highest
    over seeds, as bar lengths below and above), and the largest abs(theta_e) in the last 30 s
    (the worst seed; None for tables from before it was recorded)."""
    means = pd.concat([t.sse_mean_deg for t in tables], axis=1)
    centre = means.mean(axis=1)
    low = pd.concat([t.sse_min_deg for t in tables], axis=1).min(axis=1)
    high = pd.concat([t.sse_max_deg for t in tables], axis=1).max(axis=1)
    last = None
    if all("last_abs_max_deg" in t for t in tables):
        last = pd.concat([t.last_abs_max_deg for t in tables], axis=1).max(axis=1)
    return means.index.to_numpy(), centre, (centre - low, high - centre), last


def _sse_label(name: str, tables: list[pd.DataFrame]) -> str:
    return name if len(tables) == 1 else f"{name} ({len(tables)} seeds)"


SSE_KEY = "markers: mean SSE; bars: min-max of theta_e after settling; shaded: max abs(theta_e), last 30 s"


def fig9(results: dict[str, dict], out: Path) -> list[Path]:
    """Mean steady-state error per target (`_sse_series`: the same marks for one policy or a
    configuration's seeds). The lower panel is the same plot at +-15 deg, where the paper's
    +-5 deg band can be read."""
    groups = _by_configuration(results)
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=(9, 7.5), sharex=True, height_ratios=(3, 2))
    width = 10.0 / (len(groups) + 1)
    bound = PAPER["fig9_sse_bound_deg"]
    for panel in (ax, zoom):
        for i, (name, tables) in enumerate(groups.items()):
            targets, centre, yerr, last = _sse_series(tables)
            x = targets + (i - (len(groups) - 1) / 2) * width
            bars = panel.errorbar(x, centre, yerr=yerr, fmt="s", ms=4, capsize=2, label=_sse_label(name, tables))
            if last is not None:
                panel.vlines(x, -last, last, colors=bars[0].get_color(), lw=4, alpha=0.25)
        panel.axhspan(-bound, bound, color="k", alpha=0.08, label="paper: |SSE| <= 5 deg")  # grey: no policy's colour
        panel.set(ylabel="steady-state error (deg)")
        panel.grid(alpha=0.3)
    ax.set(title="Fig 9: error after settling")
    ax.legend(fontsize=8, title=SSE_KEY, title_fontsize=7)
    zoom.set(xlabel="target angle (deg)", ylim=(-3 * bound, 3 * bound))
    zoom.set_title("the same, within +-15 deg", fontsize=9)
    return _save(fig, out, "fig9_steady_state_error")


def fig_comparison(results: dict[str, dict], out: Path) -> list[Path]:
    """Every configuration's yaw grid in its own panel (Fig 9's marks at +-15 deg), titled with
    its summary, so configurations are compared side by side instead of on top of each other."""
    groups = _by_configuration(results)
    cols = min(3, len(groups))
    rows = math.ceil(len(groups) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.2 * rows), sharex=True, sharey=True, squeeze=False)
    bound = PAPER["fig9_sse_bound_deg"]
    for panel, (name, tables) in zip(axes.flat, groups.items()):
        targets, centre, yerr, last = _sse_series(tables)
        bars = panel.errorbar(targets, centre, yerr=yerr, fmt="s", ms=3, capsize=1.5)
        if last is not None:
            panel.vlines(targets, -last, last, colors=bars[0].get_color(), lw=3, alpha=0.25)
            held = np.mean([(t.last_abs_max_deg <= bound).sum() for t in tables])
            summary = f"held {held:.1f} / {len(targets)}"
        else:
            summary = ""
        swing = np.mean([t.sse_abs_max_deg.median() for t in tables])
        panel.axhspan(-bound, bound, color="k", alpha=0.08)
        panel.set_title(f"{_sse_label(name, tables)}\n{summary}, median swing {swing:.1f} deg", fontsize=9)
        panel.set(ylim=(-3 * bound, 3 * bound))
        panel.grid(alpha=0.3)
    for panel in axes.flat[len(groups) :]:
        panel.set_visible(False)
    for panel in axes[-1]:
        panel.set_xlabel("target angle (deg)")
    for panel in axes[:, 0]:
        panel.set_ylabel("error (deg)")
    fig.suptitle(f"The yaw grid of every configuration ({SSE_KEY}; grey: the paper's +-5 deg)", fontsize=9)
    return _save(fig, out, "comparison_yaw_grid")


def fig_robustness(results: dict[str, dict], out: Path) -> list[Path]:
    """The robustness suite: average abs(theta_e) and targets settled against the scale factor,
    one column per parameter group, one line per policy (a configuration with seeds: their mean,
    band min-max)."""
    from fishrl.eval.metrics import robustness_summary

    summaries: dict[str, list[pd.DataFrame]] = {}
    for label, r in results.items():
        summaries.setdefault(configuration(label), []).append(robustness_summary(r["table"]))
    groups = list(dict.fromkeys(g for tables in summaries.values() for t in tables for g in t.group))
    fig, axes = plt.subplots(2, len(groups), figsize=(4.5 * len(groups), 6.5), squeeze=False, sharex=True)
    panels = (
        ("mean_abs_error_deg", 0, "o-", ""),
        ("settled", 1, "o-", " settled"),
        ("held_5deg_last", 1, "s--", " held"),
    )
    for k, (name, tables) in enumerate(summaries.items()):
        colour = f"C{k}"
        for j, group in enumerate(groups):
            for metric, i, style, suffix in panels:
                values = pd.concat([t[t.group == group].set_index("factor")[metric] for t in tables], axis=1)
                ax = axes[i, j]
                ax.plot(values.index, values.mean(axis=1), style, color=colour, ms=4, label=name + suffix)
                if len(tables) > 1:
                    ax.fill_between(values.index, values.min(axis=1), values.max(axis=1), color=colour, alpha=0.2)
    n_targets = int(max(t.settled.max() for tables in summaries.values() for t in tables))
    factors = sorted({f for tables in summaries.values() for t in tables for f in t.factor})
    for j, group in enumerate(groups):
        axes[0, j].set(title=group, ylabel="average |theta_e| (deg)" if j == 0 else None)
        axes[1, j].set(xlabel="scale factor", ylim=(-1, n_targets + 1))
        axes[1, j].set_ylabel("targets: settled / held +-5 deg, last 30 s" if j == 0 else "")
        for ax in axes[:, j]:
            ax.set_xscale("log", base=2)
            ax.set_xticks(factors, [f"{f:g}" for f in factors])
            ax.minorticks_off()
            ax.axvline(1.0, color="k", lw=0.8, ls=":")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[1, 0].legend(fontsize=8)
    fig.suptitle("Robustness: the yaw grid on fish scaled from Table 1")
    fig.tight_layout()
    return _save(fig, out, "robustness")


def fig_validation_curves(run_dirs: Sequence[str | Path], out: Path) -> list[Path]:
    """Training runs side by side: the validation grid's average abs(theta_e) against the run's
    own wall time (collection + updates + validation, from metrics.csv), one line per configuration
    (its card's label without the seed, `card_label`, which names the algorithm beside DDPG; the
    folder's name where there is no card), the mean over its seeds and the min-max band on a common
    time axis: which configuration gets the best grid in the same wall time. Runs of different
    configurations are never averaged together."""
    from fishrl.run.card import card_label

    curves: dict[str, list[pd.Series]] = {}
    for d in map(Path, run_dirs):
        try:
            name = configuration(card_label(d))
        except RunFileError:  # no card: the folder names the run
            name = d.name
        m = pd.read_csv(d / "metrics.csv").dropna(subset=["eval/mean_abs_error_deg"])
        wall = (m["time/collect"] + m["time/update"] + m["time/eval"]) / 60.0
        curves.setdefault(name, []).append(pd.Series(m["eval/mean_abs_error_deg"].to_numpy(), index=wall.to_numpy()))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, runs in curves.items():
        grid = np.linspace(0, min(r.index.max() for r in runs), 60)
        values = np.stack([np.interp(grid, r.index, r.cummin().to_numpy()) for r in runs])
        label = f"{name} (best so far; mean of {len(runs)} seeds, band min-max)" if len(runs) > 1 else name
        (line,) = ax.plot(grid, values.mean(0), label=label)
        if len(runs) > 1:
            ax.fill_between(grid, values.min(0), values.max(0), color=line.get_color(), alpha=0.2)
    ax.set(
        xlabel="training wall time (min): collection + updates + validation",
        ylabel="validation: average |theta_e| (deg)",
        title="Validation grid during training (the policy_best.pt so far)",
        yscale="log",
    )
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return _save(fig, out, "validation_vs_wall_time")


def fig10(results: dict[str, dict], out: Path, suite: str) -> list[Path]:
    fig, axes = plt.subplots(1, len(results), figsize=(6 * len(results), 5.5), squeeze=False)
    for ax, (label, r) in zip(axes[0], results.items()):
        tr = r["traj"]
        for case, g in tr.groupby("case", sort=False):
            ax.plot(g.x, g.y, lw=1, label=f"start {case}" if suite == "line" else None)
            ax.plot(g.x.iloc[0], g.y.iloc[0], "ko", ms=3)
        if suite == "waypoints":
            meta = json.loads((r["dir"] / "eval_meta.json").read_text())
            pts = np.array(
                meta["kwargs"].get("task", {}).get("waypoints", [[16, 16], [-16, 16], [-16, -16], [16, -16]])
            )
            ax.plot(*np.vstack([pts, pts[:1]]).T, "r--", lw=0.8)
            for k, (x, y) in enumerate(pts):
                ax.add_patch(plt.Circle((x, y), 1.0, color="r", alpha=0.3))
                ax.annotate(f"w{k + 1}", (x, y), textcoords="offset points", xytext=(5, 5))
        else:
            xs = np.array([tr.x.min() - 5, tr.x.max() + 5])
            ax.plot(xs, 0 * xs, "r--", lw=0.8, label="target line")
            ax.legend(fontsize=7)
        ax.set(xlabel="x (cm)", ylabel="y (cm)", title=f"{label}")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    name = "fig10a_waypoints" if suite == "waypoints" else "fig10b_line"
    fig.suptitle("Fig 10A: waypoint following" if suite == "waypoints" else "Fig 10B: line following")
    return _save(fig, out, name)


# Student's t quantiles t(0.975, n - 1) for n = 2..10 (scipy is not a runtime dependency)
def paper_view(by_label: dict[str, dict], recommended: str | None) -> dict[str, dict]:
    """The policies the paper's figures draw: the `recommended` configuration's seeds and the
    baseline, where the results hold that configuration; otherwise all of them."""
    keep = {lb: r for lb, r in by_label.items() if configuration(lb) in (recommended, "baseline")}
    return keep if recommended is not None and any(configuration(lb) == recommended for lb in keep) else by_label


def make_figures(
    result_dirs: list[str | Path], out: str | Path, run_dirs: Sequence[str | Path] = (), recommended: str | None = None
) -> list[Path]:
    """Figs 7-10, the robustness figure and paper_comparison.md from evaluation results; with
    `run_dirs` (training runs), also their validation curves against wall time. With
    `recommended` (a configuration, e.g. yaw_hold_l1_stronger), Figs 7-10 show it beside the
    baseline and the paper, and `comparison_yaw_grid` every configuration in its own panel;
    paper_comparison.md has a column for each."""
    res = load_results(result_dirs) if result_dirs else {}
    configurations = {configuration(lb) for by_label in res.values() for lb in by_label}
    if res and recommended is not None and recommended not in configurations:
        raise ConfigError(
            f"recommended = {recommended!r} is none of the results' configurations "
            f"({sorted(configurations)}); name one or leave it null."
        )
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = fig_validation_curves(run_dirs, out) if run_dirs else []
    if not res:
        return written
    if "yaw_manoeuvre" in res:
        written += fig7(paper_view(res["yaw_manoeuvre"], recommended), out)
    if "yaw_grid" in res:
        grid = paper_view(res["yaw_grid"], recommended)
        written += fig8(grid, out) + fig9(grid, out)
        if recommended is not None:
            written += fig_comparison(res["yaw_grid"], out)
    for suite in ("waypoints", "line"):
        if suite in res:
            written += fig10(paper_view(res[suite], recommended), out, suite)
    if "robustness" in res:
        written += fig_robustness(res["robustness"], out)
        (out / "robustness.md").write_text(robustness_table(res["robustness"]))
        written.append(out / "robustness.md")
    if set(res) & {"yaw_grid", "yaw_manoeuvre", "waypoints", "line"}:  # the paper's suites
        md = out / "paper_comparison.md"
        md.write_text(comparison_table(res))
        written.append(md)
    tables = out / "tables"
    tables.mkdir(exist_ok=True)
    for suite, by_label in res.items():
        for label, r in by_label.items():
            path = tables / f"{path_safe(label)}_{suite}.csv"  # a label is a result file's word: never a path
            written.append(atomic_write_text(path, r["table"].to_csv(index=False)))
    return written


@hydra.main(version_base="1.3", config_path="conf", config_name="figures")
def _main(cfg: DictConfig) -> None:
    from hydra.core.hydra_config import HydraConfig

    out = cfg.out if cfg.out is not None else HydraConfig.get().runtime.output_dir
    for p in make_figures(list(cfg.results), out, list(cfg.get("runs", [])), cfg.get("recommended")):
        log.info("wrote %s", p)
    log.info("figures in %s", Path(out).resolve())


if __name__ == "__main__":
    _main()
