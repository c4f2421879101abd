"""How fast can the fish swim while its heading stays within a band? The model's open-loop front.

    python sweeps/gait_front.py                 # 1,500 random periodic gaits, 80 s each (~20 s here)
    python sweeps/gait_front.py --gaits 5000 --out gait_front.csv

Each gait holds u1 and u2 to a sine or square wave of its own amplitude (0-25 V), a period of 1-4 s
(2-8 action steps of t_a = 0.5 s) and a lag of u1 behind u2 in action steps. After 30 s of
start-up, the net speed is the displacement over the remaining 50 s, the heading swing the
peak-to-peak of theta about its straight-line trend (a steady turn the closed loop could cancel).
Prints, for each swing limit, the fastest gait within it among those whose steady turn is under
2 deg/s. Why it matters: the yaw grid's hold asks |theta_e| <= 5 deg (a 10 deg band) and the
waypoint square ~0.2 cm/s (docs/reproduction.md, "One agent").
"""

from __future__ import annotations

import argparse
import math

import torch

from fishrl.physics.simulator import FishSimulator
from fishrl.physics.state import IDX, rest_state


def gait_front(n: int, duration_s: float = 80.0, settle_s: float = 30.0, seed: int = 0):
    g = torch.Generator().manual_seed(seed)
    amp = torch.rand(n, 2, generator=g, dtype=torch.float64) * 25.0
    period = torch.randint(2, 9, (n,), generator=g)
    lag = torch.randint(0, 8, (n,), generator=g)
    square = torch.rand(n, generator=g) < 0.5
    sim = FishSimulator(batch_size=n)
    state = rest_state(n)
    t_a = sim.sim.t_s * sim.sim.steps_per_action
    theta, xy = [], []
    for k in range(int(duration_s / t_a)):
        waves = []
        for shift in (lag, torch.zeros_like(lag)):  # u1 lags u2 by `lag` action steps
            w = torch.sin(2 * math.pi * ((k - shift) % period) / period + 0.3)
            waves.append(torch.where(square, torch.sign(w), w))
        action = (amp * torch.stack(waves, -1)).float()
        state, traj = sim.advance(state, action, record=True)
        if k * t_a >= settle_s:
            theta.append(traj[:, :, IDX["theta"]])
            xy.append(traj[:, :, [IDX["x"], IDX["y"]]])
    th, pos = torch.cat(theta).double(), torch.cat(xy).double()
    t = torch.arange(th.shape[0], dtype=torch.float64) * sim.sim.t_s
    basis = torch.stack([t, torch.ones_like(t)], -1)
    fit = torch.linalg.lstsq(basis, th).solution
    residual = th - basis @ fit
    swing = torch.rad2deg(residual.max(0).values - residual.min(0).values)
    speed = (pos[-1] - pos[0]).norm(dim=-1) / t[-1]
    turn = torch.rad2deg(fit[0])
    return {
        "u1_amp": amp[:, 0],
        "u2_amp": amp[:, 1],
        "period_s": period * t_a,
        "lag_steps": lag,
        "square": square,
        "speed_cm_s": speed,
        "swing_deg": swing,
        "turn_deg_s": turn,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--gaits", type=int, default=1500)
    parser.add_argument("--out", default=None, help="a CSV of every gait")
    args = parser.parse_args()
    if args.gaits < 1:
        parser.error(f"--gaits {args.gaits}: give a number of gaits >= 1")
    torch.set_num_threads(1)
    front = gait_front(args.gaits)
    steady = torch.isfinite(front["swing_deg"]) & (front["turn_deg_s"].abs() < 2.0)
    for limit in (5, 10, 15, 20, 30, 45):
        ok = steady & (front["swing_deg"] <= limit)
        best = torch.where(ok, front["speed_cm_s"], torch.zeros_like(front["speed_cm_s"])).argmax()
        row = {k: float(v[best]) for k, v in front.items()}
        print(
            f"swing_limit_deg={limit} best_speed_cm_s={row['speed_cm_s']:.3f} gaits={int(ok.sum())} "
            f"(u1 {row['u1_amp']:.1f} V, u2 {row['u2_amp']:.1f} V, period {row['period_s']:.1f} s, "
            f"lag {int(row['lag_steps'])}, {'square' if row['square'] else 'sine'}, turn {row['turn_deg_s']:.2f} deg/s)"
        )
    if args.out:
        import pandas as pd

        pd.DataFrame({k: v.numpy() for k, v in front.items()}).to_csv(args.out, index=False)


if __name__ == "__main__":
    main()
