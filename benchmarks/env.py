"""Environment throughput: rendered frames/s and env action-steps/s (pixels and state).

    python benchmarks/env.py                  # B = 1, 64, 1024; all cores
    python benchmarks/env.py --threads 1 --batch 1024

Ends with lines `B=<n> obs=<pixels|state> env_steps_per_s=<x>` and `B=<n> frames_per_s=<x>`, and
`gym obs=<pixels|state> env_steps_per_s=<x>` for one gymnasium env.
"""

from __future__ import annotations

import argparse
import os
import time

import gymnasium as gym
import numpy as np
import torch

import fishrl.envs  # noqa: F401  (registers the gymnasium envs)
from fishrl.envs.factory import make_env
from fishrl.render import BodyRenderer


def timed(fn, min_seconds: float, warm: int = 1) -> float:
    """Calls of `fn` per second, over at least `min_seconds` and 3 calls, after `warm` untimed ones
    (warm-up, compilation)."""
    for _ in range(warm):
        fn()
    n, start = 0, time.perf_counter()
    while True:
        fn()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds and n >= 3:
            return n / elapsed


def frames_per_s(batch: int, seconds: float) -> float:
    renderer = BodyRenderer()
    g = np.random.default_rng(0)
    psi1, psi2 = g.uniform(-0.8, 0.8, batch), g.uniform(-0.8, 0.8, batch)
    return batch * timed(lambda: renderer.masks(psi1, psi2), seconds)


def env_steps_per_s(batch: int, obs: str, threads: int, seconds: float) -> float:
    env = make_env(
        obs={"mode": obs},
        env={"num_envs": batch},
        sim={"num_threads": threads},
        task={"name": "yaw", "terminate_on_target": False},
    )
    td = env.reset()
    g = torch.Generator().manual_seed(0)

    def step():
        nonlocal td
        td["action"] = (torch.rand(batch, 2, generator=g) * 2 - 1) * 25
        _, td = env.step_and_maybe_reset(td)

    return batch * timed(step, seconds)


def gym_steps_per_s(obs: str, seconds: float) -> float:
    env = gym.make("fishrl/FishYaw-v0", obs=obs)
    env.reset(seed=0)
    action = env.action_space.sample()

    def step():
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset()

    return timed(step, seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, nargs="+", default=[1, 64, 1024])
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    import numba

    numba.set_num_threads(min(args.threads, numba.config.NUMBA_NUM_THREADS))
    print(f"# fishrl env benchmark: threads={args.threads}, float32 RK4, 128x128 images")
    lines = []
    print(f"{'B':>6} {'frames/s':>12} {'steps/s pixels':>15} {'steps/s state':>14}")
    for b in args.batch:
        f = frames_per_s(b, args.seconds)
        p = env_steps_per_s(b, "pixels", args.threads, args.seconds)
        s = env_steps_per_s(b, "state", args.threads, args.seconds)
        print(f"{b:>6} {f:>12,.0f} {p:>15,.0f} {s:>14,.0f}", flush=True)
        lines += [
            f"B={b} obs=pixels env_steps_per_s={p:.0f}",
            f"B={b} obs=state env_steps_per_s={s:.0f}",
            f"B={b} frames_per_s={f:.0f}",
        ]
    for obs in ("pixels", "state"):
        lines.append(f"gym obs={obs} env_steps_per_s={gym_steps_per_s(obs, args.seconds):.0f}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
