"""Training throughput: env steps/s and gradient updates/s of an experiment, in steady state.

    python benchmarks/train.py                                   # fast_yaw and paper (Table 1)
    python benchmarks/train.py --experiment fast_yaw --frames 30000

Runs `fishrl.train.train` for a bounded number of frames in a temporary folder and measures the
rate between the first log row after learning starts and the last one (so compile time and the
random warm-up are excluded). Ends with lines `experiment=<name> env_steps_per_s=<x>
updates_per_s=<y>`.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import pandas as pd
from hydra import compose, initialize_config_dir
from omegaconf import open_dict

from fishrl.train import train

CONF = Path(__file__).resolve().parents[1] / "conf"
DEFAULT_FRAMES = {"fast_yaw": 40_000, "paper": 600}


def measure(experiment: str, frames: int, overrides: list[str]) -> dict:
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose(
            "train",
            overrides=[
                f"experiment={experiment}",
                f"collector.total_frames={frames}",
                "progress_bar=false",
                "logger=none",
                "checkpoint.interval_frames=10000000",
                *overrides,
            ],
        )
    warm = int(cfg.collector.init_random_frames)
    with open_dict(cfg):  # about 8 rows of metrics after the warm-up
        cfg.logger.interval_frames = max(int(cfg.collector.frames_per_batch), (frames - warm) // 8)
    with tempfile.TemporaryDirectory() as tmp:
        train(cfg, Path(tmp))
        m = pd.read_csv(Path(tmp) / "metrics.csv")
    m["wall"] = m["time/collect"] + m["time/update"]
    learning = m[m["train/updates"] > 0]
    a, b = learning.iloc[0], learning.iloc[-1]
    wall = b.wall - a.wall
    return {
        "experiment": experiment,
        "env_steps_per_s": (b.frames - a.frames) / wall,
        "updates_per_s": (b["train/updates"] - a["train/updates"]) / wall,
        "update_share": (b["time/update"] - a["time/update"]) / wall,
        "frames_measured": int(b.frames - a.frames),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiment", nargs="+", default=["fast_yaw", "paper"])
    parser.add_argument("--frames", type=int, default=None)
    parser.add_argument("overrides", nargs="*", help="extra Hydra overrides, e.g. torch_threads=2")
    args = parser.parse_args()
    rows = [measure(e, args.frames or DEFAULT_FRAMES.get(e, 5000), args.overrides) for e in args.experiment]
    print(pd.DataFrame(rows).to_string(index=False))
    for r in rows:
        print(
            f"experiment={r['experiment']} env_steps_per_s={r['env_steps_per_s']:.1f} "
            f"updates_per_s={r['updates_per_s']:.1f}"
        )


if __name__ == "__main__":
    main()
