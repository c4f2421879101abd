"""Score every validated round of a run (`validation.keep_each=true`) on the test grid and on two
validation grids, to see which validation keeps the round that tests best (docs/reproduction.md,
"Which round to keep"):

    python sweeps/score_rounds.py RUN_DIR [RUN_DIR ...]     # -> RUN_DIR/rounds.csv, one row a round,
                                                            #    and rounds.png (test grid per round)

A round already in RUN_DIR/rounds.csv with the same policy file (its sha1) and the same grids
(their steps and offsets, the `grids` column) is not scored again, so the script can follow a run
as it trains; `--fresh` scores every round anew.

Grids: `test` (fishrl-eval eval=yaw_grid: -170..180 deg at 10 deg steps), `val36` (the default
validation: -175..175 at 10) and `val72` (hold_pixels_distilled's: -177.5..177.5 at 5), 60 s each,
from theta = 0, on the run's own observation, fish and sim (its .hydra/overrides.yaml, composed
as fishrl-train composed it). Why a script: fishrl-eval scores one policy a process; this scores a
run's twenty in one, ~5 s a round on one thread."""

from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

import pandas as pd
import torch
import yaml
from hydra import compose, initialize_config_dir
from tqdm import tqdm

from fishrl.agents.checkpoint import load_policy
from fishrl.agents.networks import speed_command_of
from fishrl.config.convert import typed
from fishrl.eval.metrics import yaw_grid_summary
from fishrl.eval.policies import actor_policy
from fishrl.eval.suites import yaw_grid

CONF = Path(__file__).resolve().parents[1] / "conf"
GRIDS = {"test": (10.0, 0.0), "val36": (10.0, 5.0), "val72": (5.0, 2.5)}  # (step_deg, offset_deg)
KEYS = ("settled", "held_5deg_last", "sse_within_5deg", "median_swing_deg", "mean_last_abs_max_deg")


def file_sha1(path: Path) -> str:
    return hashlib.sha1(path.read_bytes()).hexdigest()


def grids_key() -> str:
    """The grids a row was scored on, names with step and offset: a change to either rescores."""
    return " ".join(f"{name}:{step:g}+{offset:g}" for name, (step, offset) in GRIDS.items())


def check_run(run: Path) -> tuple[Path, list[Path]]:
    """The run's overrides file and validated policies, or exit naming what is missing."""
    overrides_file, validated = run / ".hydra" / "overrides.yaml", run / "checkpoints" / "validated"
    policies = sorted(validated.glob("policy_*.pt"))
    if not overrides_file.is_file() or not policies:
        need = f"{overrides_file} and {validated}/policy_*.pt"
        sys.exit(f"{run}: needs {need} (a fishrl-train run with validation.keep_each=true)")
    return overrides_file, policies


def score_run(run: Path, known: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row a validated round; rows of `known` (an earlier rounds.csv) whose policy file is
    unchanged and that were scored on these grids are reused."""
    overrides_file, policies = check_run(run)
    overrides = [o for o in yaml.safe_load(overrides_file.read_text()) if not o.startswith("hydra")]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = typed(compose("train", overrides=overrides), "fishrl-train")
    grids, reuse = grids_key(), {}
    if known is not None and {"sha1", "grids"} <= set(known.columns):
        reuse = {r["sha1"]: r for r in known.to_dict("records") if r["grids"] == grids}
    rows: list[dict] = []
    for path in tqdm(policies, desc=run.name, unit="round"):
        sha1 = file_sha1(path)
        if sha1 in reuse:
            rows.append(reuse[sha1] | {"round": len(rows) + 1})
            continue
        actor, _, meta = load_policy(path)
        policy = actor_policy(actor, speed_command_of(cfg.task))
        row = {"round": len(rows) + 1, "frames": meta["frames"], "sha1": sha1, "grids": grids}
        for name, (step, offset) in GRIDS.items():
            table, _ = yaw_grid(
                policy, cfg.obs, cfg.fish, cfg.sim, 60.0, step, cfg.task.threshold_deg, offset_deg=offset
            )
            row |= {f"{name}/{k}": v for k, v in yaw_grid_summary(table).items() if k in KEYS}
        rows.append(row)
    return pd.DataFrame(rows)


def plot_rounds(rounds: pd.DataFrame, kept_frames: float | None, path: Path) -> None:
    """Each round's test-grid hold and swing against frames, the hold targets dashed and the round
    the validation kept (policy_best.pt) marked: where a run converges, and how much rounds vary."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (held, swing) = plt.subplots(2, 1, sharex=True, figsize=(7, 4.5), constrained_layout=True)
    held.plot(rounds.frames, rounds["test/held_5deg_last"], ".-", lw=0.8)
    held.axhline(34, ls="--", c="grey", lw=0.8)
    held.set(ylabel="held within 5 deg,\nlast 30 s (of 36)", ylim=(-1, 37), title=path.parent.name)
    swing.plot(rounds.frames, rounds["test/median_swing_deg"], ".-", lw=0.8)
    swing.axhline(10, ls="--", c="grey", lw=0.8)
    swing.set(ylabel="median swing (deg)", xlabel="frames", ylim=(0, 30))
    if kept_frames is not None:
        for ax in (held, swing):
            ax.axvline(kept_frames, c="tab:red", lw=0.8, label="kept (policy_best.pt)")
        held.legend(loc="lower right", fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=Path, metavar="RUN_DIR", help="fishrl-train run folders")
    parser.add_argument("--fresh", action="store_true", help="score every round anew, reusing no row")
    args = parser.parse_args()
    for run_dir in args.runs:  # every folder checked before any is scored
        check_run(run_dir)
    torch.set_num_threads(1)
    for run_dir in args.runs:
        out, best = run_dir / "rounds.csv", run_dir / "checkpoints" / "policy_best.pt"
        known = pd.read_csv(out) if out.is_file() and not args.fresh else None
        rounds = score_run(run_dir, known)
        rounds.to_csv(out, index=False, float_format="%.4f")
        plot_rounds(rounds, load_policy(best)[2]["frames"] if best.is_file() else None, out.with_suffix(".png"))
        print(f"{out}, {out.with_suffix('.png')}")
