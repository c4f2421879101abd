"""Score every validated round of a run (`validation.keep_each=true`) on the test grid and on two
validation grids, to see which validation keeps the round that tests best (docs/reproduction.md,
"Which round to keep"):

    python sweeps/score_rounds.py RUN_DIR [RUN_DIR ...]     # -> RUN_DIR/rounds.csv, one row a round

Grids: `test` (fishrl-eval eval=yaw_grid: -170..180 deg at 10 deg steps), `val36` (the default
validation: -175..175 at 10) and `val72` (hold_pixels_distilled's: -177.5..177.5 at 5), 60 s each,
from theta = 0, on the run's own observation, fish and sim (its .hydra/overrides.yaml, composed
as fishrl-train composed it). Why a script: fishrl-eval scores one policy a process; this scores a
run's twenty in one, ~5 s a round on one thread."""

from __future__ import annotations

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


def score_run(run: Path) -> pd.DataFrame:
    overrides_file, validated = run / ".hydra" / "overrides.yaml", run / "checkpoints" / "validated"
    policies = sorted(validated.glob("policy_*.pt"))
    if not overrides_file.is_file() or not policies:
        need = f"{overrides_file} and {validated}/policy_*.pt"
        sys.exit(f"{run}: needs {need} (a fishrl-train run with validation.keep_each=true)")
    overrides = [o for o in yaml.safe_load(overrides_file.read_text()) if not o.startswith("hydra")]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = typed(compose("train", overrides=overrides), "fishrl-train")
    rows: list[dict[str, float]] = []
    for path in tqdm(policies, desc=run.name, unit="round"):
        actor, _, meta = load_policy(path)
        policy = actor_policy(actor, speed_command_of(cfg.task))
        row = {"round": len(rows) + 1, "frames": meta["frames"]}
        for name, (step, offset) in GRIDS.items():
            table, _ = yaw_grid(
                policy, cfg.obs, cfg.fish, cfg.sim, 60.0, step, cfg.task.threshold_deg, offset_deg=offset
            )
            row |= {f"{name}/{k}": v for k, v in yaw_grid_summary(table).items() if k in KEYS}
        rows.append(row)
    return pd.DataFrame(rows)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    torch.set_num_threads(1)
    for run_dir in map(Path, sys.argv[1:]):
        score_run(run_dir).to_csv(run_dir / "rounds.csv", index=False, float_format="%.4f")
        print(f"{run_dir / 'rounds.csv'}")
