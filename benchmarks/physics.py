"""Physics throughput: fish-physics-steps/s and simulated seconds per wall second.

    python benchmarks/physics.py                      # fused kernel, float32, RK4, all cores
    python benchmarks/physics.py --backend eager --batch 1 4096
    python benchmarks/physics.py --threads 1

Ends with one line per batch size: `B=<n> fish_steps_per_s=<x>`.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import torch

from fishrl.physics import FishSimulator, SimConfig, rest_state


def measure(batch: int, sim_cfg: SimConfig, min_seconds: float) -> dict:
    sim = FishSimulator(sim=sim_cfg, batch_size=batch)
    g = torch.Generator().manual_seed(0)
    state = rest_state(batch, sim.dtype, theta=torch.rand(batch, generator=g) * 6 - 3)
    actions = [(torch.rand(batch, 2, generator=g) * 2 - 1) * 25 for _ in range(16)]
    state, _ = sim.advance(state, actions[0])  # warm-up (and compile)
    steps = sim.sim.steps_per_action
    n_actions, start = 0, time.perf_counter()
    while True:
        state, _ = sim.advance(state, actions[n_actions % len(actions)])
        n_actions += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds and n_actions >= 2:
            break
    assert torch.isfinite(state).all()
    fish_steps = batch * steps * n_actions / elapsed
    return {
        "B": batch,
        "fish_steps_per_s": fish_steps,
        "action_steps_per_s": fish_steps / steps,
        "sim_s_per_wall_s": fish_steps * sim.sim.t_s,
        "realtime_factor_per_fish": fish_steps * sim.sim.t_s / batch,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, nargs="+", default=[1, 64, 1024, 4096, 16384])
    parser.add_argument("--backend", default="numba", choices=["numba", "eager"])
    parser.add_argument("--precision", default="float32", choices=["float32", "float64"])
    parser.add_argument("--integrator", default="rk4", choices=["rk4", "euler"])
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--seconds", type=float, default=2.0, help="minimum timing per batch size")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    cfg = SimConfig(
        backend=args.backend, precision=args.precision, integrator=args.integrator, num_threads=args.threads
    )
    print(
        f"# fishrl physics benchmark: backend={args.backend} precision={args.precision} "
        f"integrator={args.integrator} threads={args.threads} t_s={cfg.t_s} t_a={cfg.t_a}"
    )
    print(
        f"# machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"python {platform.python_version()}, torch {torch.__version__}"
    )
    header = f"{'B':>6} {'fish-steps/s':>14} {'actions/s':>12} {'sim s/wall s':>13} {'x realtime/fish':>16}"
    print(header)
    rows = []
    for batch in args.batch:
        r = measure(batch, cfg, args.seconds)
        rows.append(r)
        print(
            f"{r['B']:>6} {r['fish_steps_per_s']:>14,.0f} {r['action_steps_per_s']:>12,.0f} "
            f"{r['sim_s_per_wall_s']:>13,.0f} {r['realtime_factor_per_fish']:>16,.1f}",
            flush=True,
        )
    for r in rows:
        print(f"B={r['B']} fish_steps_per_s={r['fish_steps_per_s']:.0f}")


if __name__ == "__main__":
    main()
