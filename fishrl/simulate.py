"""`fishrl-simulate`: run the fish model open loop and write its trajectory (CSV) and a plot (PNG).

fishrl-simulate                                   # 25 V step on u2 for 20 s
fishrl-simulate input=square input.one_sided=true input.amplitude=10 duration=30
fishrl-simulate input=file input.path=U.csv duration=20 precision=float64 out=T.csv
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig
from tqdm import tqdm

from fishrl.config import FishParams, SimConfig, SimulateConfig, typed
from fishrl.errors import ConfigError, PhysicsError
from fishrl.physics import FishSimulator
from fishrl.physics.dynamics import outputs
from fishrl.physics.muscle import inputs_from_voltages, muscle_voltages
from fishrl.physics.params import ParamView
from fishrl.physics.state import STATE_FIELDS, rest_state
from fishrl.run.files import existing_folder, free_bytes

log = logging.getLogger(__name__)

CSV_COLUMNS = ("t",) + STATE_FIELDS + ("psi1", "psi2", "psi1_dot", "psi2_dot", "u1", "u2")


def trajectory_table(
    sim: FishSimulator, traj: torch.Tensor, actions: torch.Tensor, first_step: int = 0
) -> pd.DataFrame:
    """One row per physics step of fish 0: time, state, joint angles and rates, and the input.

    `traj` is `(n, B, 14)` from `FishSimulator.rollout` (its first row at physics step
    `first_step`), `actions` the whole run's `(n_actions, B, 2)` inputs; u1, u2 are the inputs in
    effect from each row's time on, after clipping to +-V_max.
    """
    n = traj.shape[0]
    states = traj[:, 0]
    p = ParamView(sim.table[:1].expand(n, -1))
    out = outputs(states, p)
    step = torch.arange(first_step, first_step + n)
    k = torch.clamp(step // sim.sim.steps_per_action, max=actions.shape[0] - 1)
    volts = muscle_voltages(actions[k, 0].to(sim.dtype), p.V_max)
    data = {"t": (step.double() * sim.sim.t_s).numpy().round(12)}
    data.update({name: states[:, i].double().numpy() for i, name in enumerate(STATE_FIELDS)})
    for name in ("psi1", "psi2", "psi1_dot", "psi2_dot"):
        data[name] = getattr(out, name).double().numpy()
    u = inputs_from_voltages(volts).double()
    data["u1"], data["u2"] = u[:, 0].numpy(), u[:, 1].numpy()
    return pd.DataFrame(data, columns=list(CSV_COLUMNS))


def check_writable(out: Path) -> None:
    """Refuse an output path whose folder does not exist and cannot be made, or cannot be written."""
    existing = existing_folder(out.parent)
    if existing is None or not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise ConfigError(
            f"out = {str(out)!r}: cannot write there ({existing} is not a writable folder); choose a path in a "
            "folder you can write, e.g. out=outputs/sim/trajectory.csv."
        )
    if out.is_dir():
        raise ConfigError(f"out = {str(out)!r} is a folder; give a file name, e.g. out={out / 'trajectory.csv'}.")


# At most, not on average: pandas writes a float64 in <= 24 characters ("-1.2345678901234567e-05")
# plus its comma, so 21 columns need <= 526 B a row (a 100 s step run averages ~270, a two-channel
# sine ~335: an average let a run that could not fit start and die with ENOSPC).
CSV_BYTES_PER_ROW = len(CSV_COLUMNS) * 25 + 1
CHUNK_ACTIONS = 2000  # action steps simulated and written at a time (20,000 rows at t_s = 0.01 s)
PLOT_ROWS = 200_000  # beyond this the run streams to disk and the plot reads every k-th row


def check_size(rows: int, sim: SimConfig, duration: float, out: Path | None, render: bool) -> None:
    """Refuse, before any work, a run whose output cannot fit: the CSV on its disk, the table in RAM."""
    what = f"duration = {duration:g} s at sim.t_s = {sim.t_s:g} s is {rows:,} rows"
    if out is None:
        need = rows * 8 * (len(CSV_COLUMNS) + 14)
        avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        if need > avail:
            raise ConfigError(
                f"{what}: ~{need / 2**30:.1f} GiB in memory, more than the {avail / 2**30:.1f} GiB free; give out= "
                "to stream the trajectory to a file, or shorten duration."
            )
        return
    if render and rows > PLOT_ROWS:
        raise ConfigError(
            f"{what}; render=true draws every action step and is limited to {PLOT_ROWS:,} rows "
            f"({PLOT_ROWS * sim.t_s:g} s): shorten duration or set render=false."
        )
    (folder, free), need = free_bytes(out.parent), rows * CSV_BYTES_PER_ROW
    if need > free:
        raise ConfigError(
            f"out = {str(out)!r}: {what}, a CSV of up to {need / 1e9:.3g} GB, and {folder} has "
            f"{free / 1e9:.3g} GB free; shorten duration, raise sim.t_s, or write elsewhere."
        )


def simulate(
    fish: FishParams,
    sim: SimConfig,
    signal: Any,
    duration: float,
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    out: str | Path | None = None,
    plot: bool = True,
    render: bool = False,
    progress: bool = True,
) -> pd.DataFrame:
    """Simulate one fish under an open-loop `signal` for `duration` s from rest at `pose`.

    Writes the CSV (and its PNG beside it) when `out` is given, `CHUNK_ACTIONS` action steps at a
    time, so a long run streams to disk with a progress bar; the table returned (and plotted) is
    every row up to `PLOT_ROWS` rows, else every k-th row and the last. If the physics fails, the
    rows computed so far are still written before the error is raised.
    """
    if not duration > 0 or not math.isfinite(duration):
        raise ConfigError(f"duration = {duration!r} must be a finite positive number of seconds.")
    n_steps = round(duration / sim.t_s)
    if abs(n_steps * sim.t_s - duration) > 1e-9 * max(1.0, duration):
        raise ConfigError(f"duration = {duration} s is not a multiple of sim.t_s = {sim.t_s} s.")
    n_actions = math.ceil(n_steps / sim.steps_per_action) + 1  # +1: the input shown at t = duration
    out = Path(out) if out is not None else None
    if out is not None:
        check_writable(out)  # before the simulation, not after it
    check_size(n_steps + 1, sim, duration, out, render)
    actions = signal.actions(n_actions, sim.t_a).unsqueeze(1)
    if not torch.isfinite(actions).all():
        k = int((~torch.isfinite(actions)).any(-1).any(-1).nonzero()[0])
        raise ConfigError(
            f"the input signal ({type(signal).__name__}) is not finite at t = {k * sim.t_a:g} s "
            f"(u = {actions[k, 0].tolist()}); check the input.* values (amplitude, bias, frequency, ...)."
        )
    simulator = FishSimulator(fish, sim, batch_size=1)
    state = rest_state(1, simulator.dtype, *pose)
    stride = max(1, math.ceil((n_steps + 1) / PLOT_ROWS))
    kept, written, failure = [], 0, None
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
    per_chunk = CHUNK_ACTIONS * sim.steps_per_action
    chunks = range(0, n_steps, per_chunk)
    bar = tqdm(chunks, unit="chunk", desc="simulate", disable=not progress or len(chunks) < 10)
    with open(out, "w", newline="") if out is not None else contextlib.nullcontext() as csv:
        for first in bar:
            steps = min(per_chunk, n_steps - first)
            k0 = first // sim.steps_per_action
            try:
                traj = simulator.rollout(state, actions[k0:], steps, t0=first * sim.t_s)
            except PhysicsError as err:
                failure, traj = err, err.trajectory
            table = trajectory_table(simulator, traj, actions, first)
            if first:  # its first row is the previous chunk's last
                table = table.iloc[1:]
            if csv is not None:
                table.to_csv(csv, index=False, header=first == 0)
            written += len(table)
            rows = np.arange(written - len(table), written)
            kept.append(table[(rows % stride == 0) | (rows == n_steps)] if stride > 1 else table)
            state = traj[-1]
            if failure is not None:
                break
    table = pd.concat(kept, ignore_index=True)
    if out is not None:
        log.info("wrote %s (%d rows)", out, written)
        if plot:
            from fishrl.plots import plot_trajectory

            png = plot_trajectory(table, out.with_suffix(".png"))
            log.info("wrote %s%s", png, f" (every {stride}th row)" if stride > 1 else "")
        if render:
            from fishrl.render.animation import run_contact_sheet, write_animation

            gif = write_animation(table, out.with_name(out.stem + "_animation.gif"), t_a=sim.t_a)
            sheet = run_contact_sheet(table, out.with_name(out.stem + "_observations.png"), t_a=sim.t_a)
            log.info("wrote %s and %s", gif, sheet)
    if failure is not None:
        raise PhysicsError(f"{failure} The {written} rows before it were written to {out}.") from failure
    return table


def run(cfg: SimulateConfig | DictConfig, run_dir: str | Path | None = None) -> pd.DataFrame:
    """Build the parts from a composed config and simulate (the CLI body, importable)."""
    cfg = cfg if isinstance(cfg, SimulateConfig) else typed(cfg, "simulate")
    sim = cfg.sim.replace(precision=cfg.precision)
    signal = instantiate(cfg.input)
    out = cfg.out or str(Path(run_dir or ".") / "trajectory.csv")
    torch.set_num_threads(cfg.torch_threads)
    x, y, theta = (float(v) for v in cfg.pose)  # SimulateConfig checks that there are three
    return simulate(cfg.fish, sim, signal, cfg.duration, (x, y, theta), out, cfg.plot, cfg.render)


def simulate_job(cfg: DictConfig) -> None:
    from hydra.core.hydra_config import HydraConfig

    table = run(cfg, HydraConfig.get().runtime.output_dir)
    last = table.iloc[-1]
    log.info(
        "t = %.2f s: x = %.3f cm, y = %.3f cm, theta = %.2f deg, psi2 = %.2f deg",
        last.t,
        last.x,
        last.y,
        math.degrees(last.theta),
        math.degrees(last.psi2),
    )
