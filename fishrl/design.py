"""`fishrl-design`: what a design of the fish does under fixed gaits, and a study of many designs.

The paper's conclusion points at the "optimal design of SCP-actuated soft robots". A design here
is what a builder chooses (`fishrl.config.design.DesignConfig`): how the 15 cm body splits into
its three links, the SCP muscles' stiffness, damping and thermal constant, and the supply voltage.
Each design swims two open-loop gaits, one batch of the simulator (`measure`): a tail beat (a
square wave of +-supply on u2) for its steady forward speed in body lengths per second and the
electrical energy it spends per metre (sum of V_i^2 / R_m over the muscles, Eq 6's heating), and
one-sided tail strokes for its turning rate. A sweep over `design.*` with Optuna's NSGA-II
(`fishrl-design -m +tune=design`) is the study; `python -m fishrl.design <sweep>` gathers its
trials into a table, marks the Pareto front and draws it (`study`).

    fishrl-design                                       # Table 1's fish
    fishrl-design design.c_m_scale=2 design.supply_v=15
    fishrl-design -m +tune=design                       # 200 trials, NSGA-II
    python -m fishrl.design multirun/design/<sweep> --out docs/design
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from fishrl.config import FishParams, SimConfig, typed
from fishrl.config.design import DesignConfig, DesignStudyConfig, GaitConfig
from fishrl.errors import ConfigError
from fishrl.physics.muscle import heating_voltages, muscle_voltages
from fishrl.physics.simulator import FishSimulator
from fishrl.physics.state import IDX, rest_state

log = logging.getLogger(__name__)

OBJECTIVES = ("speed_bl_s", "turn_deg_s", "energy_j_per_m")  # maximise, maximise, minimise
RESULT = "design.json"


def gait_actions(gait: GaitConfig, t_a: float, supply_v: torch.Tensor) -> torch.Tensor:
    """`(steps, 2 n, 2)` inputs: for each of n designs a tail beat (row 2i) and one-sided tail
    strokes (row 2i + 1), square waves on u2 at that design's supply voltage; u1 = 0."""
    per = gait.period_s / t_a
    if abs(per - round(per)) > 1e-9 or round(per) < 2:
        raise ConfigError(f"gait.period_s = {gait.period_s} must be a whole number >= 2 of action steps ({t_a} s).")
    steps = round(gait.duration_s / t_a)
    high = (torch.arange(steps) % round(per)) < round(per) / 2  # the first half of each period
    beat = torch.where(high, 1.0, -1.0)
    stroke = torch.where(high, 1.0, 0.0)
    wave = torch.stack([beat, stroke], -1).repeat(1, len(supply_v))  # (steps, 2 n)
    u2 = wave * supply_v.repeat_interleave(2).to(wave)
    return torch.stack([torch.zeros_like(u2), u2], -1)


def measure(fishes: Sequence[FishParams], sim: SimConfig, gait: GaitConfig) -> pd.DataFrame:
    """Each fish's forward speed (body lengths / s), turning rate (deg / s) and electrical energy
    per metre (J / m) under the gaits, after `gait.settle_s` of start-up: one batch of 2 x n fish."""
    table = [f for fish in fishes for f in (fish, fish)]
    simulator = FishSimulator(table, sim, batch_size=len(table))
    t_a = sim.t_a
    supply = torch.tensor([f.V_max for f in fishes], dtype=torch.float64)
    actions = gait_actions(gait, t_a, supply)
    settle = round(gait.settle_s / t_a)
    state = rest_state(len(table), dtype=simulator.dtype)
    r_m = torch.tensor([f.R_m for f in table], dtype=torch.float64)
    energy = torch.zeros(len(table), dtype=torch.float64)
    for k, action in enumerate(actions):
        if k == settle:
            start = state.double().clone()
        state, _ = simulator.advance(state, action.to(simulator.dtype))
        if k >= settle:  # a held input: V^2 / R over the action step, each muscle that heats
            volts = heating_voltages(muscle_voltages(action.double(), simulator.p.V_max.double()), sim.heating)
            energy += (volts * volts).sum(-1) / r_m * t_a
    end, seconds = state.double(), (len(actions) - settle) * t_a
    xy = [IDX["x"], IDX["y"]]
    metres = (end[:, xy] - start[:, xy]).norm(dim=-1) / 100.0
    turn = torch.rad2deg(end[:, IDX["theta"]] - start[:, IDX["theta"]]).abs() / seconds
    body = torch.tensor([f.l1 + f.l2 + f.l3 for f in fishes], dtype=torch.float64)
    beat = slice(0, None, 2)
    return pd.DataFrame(
        {
            "speed_bl_s": (metres[beat] * 100.0 / body / seconds).numpy(),
            "turn_deg_s": turn[1::2].numpy(),
            "energy_j_per_m": (energy[beat] / metres[beat].clamp_min(1e-12)).numpy(),
        }
    )


def design_row(design: DesignConfig, fish: FishParams, numbers: dict[str, float]) -> dict:
    """One trial's record: the design's knobs, the fish they build, the measured numbers."""
    l1, l2, l3 = design.links_cm()
    return {
        **dataclasses.asdict(design),
        "l1": l1,
        "l2": l2,
        "l3": l3,
        **{f"fish.{k}": v for k, v in dataclasses.asdict(fish).items() if k in ("k_m", "b_m", "c_m", "V_max")},
        **numbers,
    }


def design_job(cfg: DictConfig | DesignStudyConfig, out: str | Path | None = None) -> tuple[float, float, float]:
    """One Hydra job: the design measured, written to design.json in `out` (the job's folder) ->
    the objectives (speed, turning rate, energy per metre) the NSGA-II sweeper ranks."""
    c = cfg if isinstance(cfg, DesignStudyConfig) else typed(cfg, "design")
    torch.set_num_threads(1)
    fish = c.design.fish(c.fish)
    numbers = measure([fish], c.sim, c.gait).iloc[0].to_dict()
    row = design_row(c.design, fish, numbers)
    folder = Path(out if out is not None else HydraConfig.get().runtime.output_dir)
    (folder / RESULT).write_text(json.dumps(row, indent=2) + "\n")
    log.info("design: %s", json.dumps(row))
    return tuple(float(numbers[k]) for k in OBJECTIVES)  # type: ignore[return-value]


def pareto(frame: pd.DataFrame) -> np.ndarray:
    """Which rows no other row dominates (faster, turning faster, spending less per metre: at least
    as good in all three, better in one)."""
    points = np.stack([frame.speed_bl_s, frame.turn_deg_s, -frame.energy_j_per_m], -1)
    better_eq = np.all(points[None, :, :] >= points[:, None, :], axis=-1)  # [i, j]: j as good as i in all
    better = np.any(points[None, :, :] > points[:, None, :], axis=-1)
    return np.logical_not(np.any(better_eq & better, axis=1))


def gather(sweep_dir: Path) -> pd.DataFrame:
    """Every trial's design.json under a sweep folder, in trial order."""
    rows = []
    for path in sorted(Path(sweep_dir).glob(f"*/{RESULT}"), key=lambda p: int(p.parent.name.split("_")[0])):
        rows.append({"trial": int(path.parent.name.split("_")[0]), **json.loads(path.read_text())})
    if not rows:
        raise ConfigError(f"{sweep_dir} holds no */{RESULT}: give the folder of a fishrl-design -m sweep.")
    return pd.DataFrame(rows)


def plot_front(frame: pd.DataFrame, reference: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    front = frame[frame.pareto]
    for ax, y, label in (
        (axes[0], "speed_bl_s", "forward speed (body lengths / s)"),
        (axes[1], "turn_deg_s", "turning rate (deg / s)"),
    ):
        ax.scatter(frame.energy_j_per_m / 1e3, frame[y], s=10, c="0.7", label="trials")
        ax.scatter(
            front.energy_j_per_m / 1e3, front[y], s=16, c="tab:blue", label="Pareto front (all three objectives)"
        )
        ax.scatter(
            reference["energy_j_per_m"] / 1e3, reference[y], marker="*", s=180, c="tab:red", label="Table 1's fish"
        )
        ax.set_xlabel("electrical energy per metre (kJ / m)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle(f"The fish's design: {len(frame)} trials (NSGA-II), the same gaits for each")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def study(sweep_dir: Path, out: Path, sim: SimConfig | None = None, gait: GaitConfig | None = None) -> pd.DataFrame:
    """The study's table (`trials.csv`: every trial, `pareto` marking the front), Table 1's fish
    measured alike (`table1.json`) and the front drawn (`pareto.png`), into `out`."""
    frame = gather(sweep_dir)
    frame["pareto"] = pareto(frame)
    reference = measure([FishParams()], sim or SimConfig(), gait or GaitConfig()).iloc[0].to_dict()
    frame["beats_table1"] = (frame.speed_bl_s > reference["speed_bl_s"]) & (
        frame.energy_j_per_m <= reference["energy_j_per_m"]
    )
    out.mkdir(parents=True, exist_ok=True)
    frame.to_csv(out / "trials.csv", index=False)
    (out / "table1.json").write_text(json.dumps(reference, indent=2) + "\n")
    (out / "summary.md").write_text(summary(frame, reference))
    plot_front(frame, reference, out / "pareto.png")
    return frame


def summary(frame: pd.DataFrame, reference: dict) -> str:
    """The front as a table beside Table 1's fish (markdown, for the docs), fastest first."""
    columns = ["l1", "l2", "l3", "k_m_scale", "b_m_scale", "c_m_scale", "supply_v", *OBJECTIVES]
    head = "| design | l1, l2, l3 (cm) | k_m, b_m, c_m (x Table 1) | supply (V) | speed (BL/s) | turn (deg/s) "
    head += "| energy (kJ/m) |"
    lines = [
        "<!-- generated by python -m fishrl.design (trials.csv, table1.json): rerun it, do not edit -->",
        f"{len(frame)} trials; {int(frame.pareto.sum())} on the Pareto front; {int(frame.beats_table1.sum())} faster "
        "than Table 1's fish at no more energy per metre.",
        "",
        head,
        "|---|---|---|---:|---:|---:|---:|",
        f"| Table 1 | 5.0, 5.0, 5.0 | 1, 1, 1 | 25.0 | {reference['speed_bl_s']:.4f} | "
        f"{reference['turn_deg_s']:.1f} | {reference['energy_j_per_m'] / 1e3:.2f} |",
    ]
    for _, r in frame[frame.pareto].sort_values("speed_bl_s", ascending=False)[["trial", *columns]].iterrows():
        lines.append(
            f"| trial {int(r.trial)} | {r.l1:.2f}, {r.l2:.2f}, {r.l3:.2f} | {r.k_m_scale:.2f}, {r.b_m_scale:.2f}, "
            f"{r.c_m_scale:.2f} | {r.supply_v:.1f} | {r.speed_bl_s:.4f} | {r.turn_deg_s:.1f} | "
            f"{r.energy_j_per_m / 1e3:.2f} |"
        )
    return "\n".join(lines) + "\n"


def fish_config(row: pd.Series, trial_of: str) -> str:
    """A `conf/fish/` file for the design of a study's row: Table 1's fish with its links, muscles and supply."""
    keys = {"l1": row.l1, "l2": row.l2, "l3": row.l3, "k_m": row["fish.k_m"], "b_m": row["fish.b_m"]}
    keys.update(c_m=row["fish.c_m"], V_max=row["fish.V_max"])
    lines = [
        "# The design study's fastest design at no more energy per metre than Table 1's fish: trial",
        f"# {int(row.trial)} of {trial_of} (docs/design/trials.csv; python -m fishrl.design ... --fish).",
        f"# Under the study's gaits: {row.speed_bl_s:.4f} body lengths/s, {row.turn_deg_s:.1f} deg/s,",
        f"# {row.energy_j_per_m:.0f} J/m. Everything else is Table 1's (mass, inertia, drag: see docs/beyond.md).",
        "defaults:",
        "  - paper",
        "  - _self_",
        *(f"{k}: {float(v)!r}" for k, v in keys.items()),
    ]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Gather a fishrl-design sweep: trials.csv, table1.json, pareto.png")
    parser.add_argument("sweep", type=Path, help="the sweep's folder (multirun/design/<time>)")
    parser.add_argument("--out", type=Path, default=Path("docs/design"), help="where to write them")
    parser.add_argument("--fish", type=Path, help="also write the fastest design beating Table 1 as this fish config")
    args = parser.parse_args(argv)
    frame = study(args.sweep, args.out)
    best = frame[frame.beats_table1].sort_values("speed_bl_s", ascending=False)
    print(f"{len(frame)} trials, {int(frame.pareto.sum())} on the front, {len(best)} beat Table 1 -> {args.out}")
    if len(best):
        print(best.head(5).to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        if args.fish is not None:
            args.fish.write_text(fish_config(best.iloc[0], f"{len(frame)}"))
            print(f"wrote {args.fish}")
    if not math.isfinite(float(frame.speed_bl_s.max())):
        raise SystemExit("a trial measured no finite speed")


if __name__ == "__main__":
    main()
