"""Stable-Baselines3's SAC, its defaults, on the hold preset's env for a wall-time budget, then the test grid.

    python benchmarks/peers/sb3_sac.py --seconds 180 --out result.json

Its defaults but one: `learning_starts` is fishrl's hold preset's 5,000 random frames (SB3's 100 is
kept by `--learning-starts 100`). Rewards are scaled x1e5 and actions are on +-1 (`common.hold_env`).
"""

from __future__ import annotations

import argparse
import time

import torch
from common import hold_env, test_grid, write_result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=180.0, help="wall-time budget for learning")
    parser.add_argument("--learning-starts", type=int, default=5000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="sb3_sac.json")
    args = parser.parse_args()
    from stable_baselines3 import SAC
    from stable_baselines3.common.callbacks import BaseCallback

    torch.set_num_threads(1)

    class Budget(BaseCallback):
        """Stop learning once the wall-time budget is spent."""

        def _on_training_start(self) -> None:
            self.start = time.perf_counter()

        def _on_step(self) -> bool:
            return time.perf_counter() - self.start < args.seconds

    model = SAC("MlpPolicy", hold_env(), learning_starts=args.learning_starts, seed=args.seed, device="cpu")
    budget = Budget()
    model.learn(total_timesteps=10**8, callback=budget)
    wall_s = time.perf_counter() - budget.start
    grid = test_grid(lambda obs: model.predict(obs, deterministic=True)[0])
    write_result(args.out, peer="sb3_sac", frames=model.num_timesteps, wall_s=wall_s, **grid)


if __name__ == "__main__":
    main()
