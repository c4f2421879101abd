"""How well the obs=camera images show what the sensors would say: a probe, not a policy.

Frames are collected from fish driven by the classical heading controller towards random targets
(theta_error and omega span what a hold and a turn see); a small CNN (the probe) is fitted to
read theta_error and omega from each observation's images, and its error on held-out frames is
printed beside a constant guess. What the probe cannot read, a policy on the same images cannot
use either; what it reads, a policy may still fail to learn.

    python benchmarks/camera_probe.py                      # obs.camera.lag_steps = 1 and 4
    python benchmarks/camera_probe.py --frames 6000 --epochs 8
"""

from __future__ import annotations

import argparse
import math
import time

import torch

from fishrl.config import StrokeControllerConfig
from fishrl.envs.factory import make_core
from fishrl.eval.policies import baseline_policy


def collect(obs: dict, frames: int, seed: int = 0) -> tuple[torch.Tensor, torch.Tensor]:
    """`frames` observations (images) and their (theta_error, omega), 32 fish at a time."""
    n = 32
    task = {"name": "yaw", "terminate_on_target": False, "retarget_prob": 0.02}
    core = make_core(obs=obs, task=task, env={"num_envs": n, "t_total": 60.0, "seed": seed})
    policy = baseline_policy(StrokeControllerConfig())
    out = core.reset()
    images, targets = [], []
    while sum(len(x) for x in images) < frames:
        action = policy({"observation": core.observe()["state"][:, :7]})
        out = core.step(action)
        state = out["state"]
        images.append(out["pixels"].clone())
        theta_e, omega = state[:, 0], state[:, 3]  # rad, rad/s
        targets.append(torch.stack([torch.sin(theta_e), torch.cos(theta_e), omega], -1))  # no wrap to learn
        if bool(core.truncated.any()):
            out = core.reset(core.truncated)
    return torch.cat(images)[:frames], torch.cat(targets)[:frames]


def probe(x: torch.Tensor, y: torch.Tensor, epochs: int, seed: int = 0) -> dict[str, float]:
    """Fit the probe on 80 % of the frames; its mean abs errors on the rest (deg, deg/s), over all
    of them and over those within 10 deg of the target (a hold), and a constant guess's."""
    torch.manual_seed(seed)
    n_train = int(0.8 * len(x))
    x = torch.nn.functional.avg_pool2d(x.float() / 255.0, 2)
    scale = y[:n_train].std(0)
    net = torch.nn.Sequential(
        torch.nn.Conv2d(x.shape[1], 16, 5, stride=2, padding=2),
        torch.nn.ReLU(),
        torch.nn.Conv2d(16, 32, 3, stride=2, padding=1),
        torch.nn.ReLU(),
        torch.nn.Conv2d(32, 32, 3, stride=2, padding=1),
        torch.nn.ReLU(),
        torch.nn.Conv2d(32, 32, 3, stride=2, padding=1),
        torch.nn.ReLU(),
        torch.nn.Flatten(),
        torch.nn.Linear(32 * 4 * 4, 128),
        torch.nn.ReLU(),
        torch.nn.Linear(128, 3),
    )
    opt = torch.optim.Adam(net.parameters(), 2e-3)
    for _ in range(epochs):
        perm = torch.randperm(n_train)
        for i in range(0, n_train, 64):
            idx = perm[i : i + 64]
            loss = torch.nn.functional.mse_loss(net(x[idx]), y[idx] / scale)
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        got = net(x[n_train:]) * scale
    want = y[n_train:]
    angle = torch.atan2(want[:, 0], want[:, 1])
    angle_err = torch.remainder(torch.atan2(got[:, 0], got[:, 1]) - angle + math.pi, 2 * math.pi) - math.pi
    omega_err = got[:, 2] - want[:, 2]
    hold = angle.abs() < math.radians(10)
    deg = math.degrees
    return {
        "theta_e": deg(angle_err.abs().mean()),
        "omega": deg(omega_err.abs().mean()),
        "theta_e_hold": deg(angle_err[hold].abs().mean()),
        "omega_hold": deg(omega_err[hold].abs().mean()),
        "guess_theta_e_hold": deg(angle[hold].abs().mean()),
        "guess_omega_hold": deg((want[hold, 2] - want[hold, 2].mean()).abs().mean()),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=6000)
    parser.add_argument("--epochs", type=int, default=8)
    args = parser.parse_args()
    torch.set_num_threads(2)
    cases = {
        "obs=pixels (the body image alone)": {"mode": "pixels"},
        "obs=camera, ego, lag_steps=1": {"mode": "camera"},
        "obs=camera, ego, lag_steps=4": {"mode": "camera", "camera": {"lag_steps": 4}},
        "obs=camera, world, lag_steps=1": {"mode": "camera", "camera": {"frame": "world"}},
    }
    print("mean abs error of the probe on held-out frames; 'hold': frames within 10 deg of the target")
    print("| images | theta_e (deg) | omega (deg/s) | theta_e, hold | omega, hold | a guess, hold | s |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, obs in cases.items():
        t0 = time.perf_counter()
        e = probe(*collect(obs, args.frames), args.epochs)
        guess = f"{e['guess_theta_e_hold']:.1f}, {e['guess_omega_hold']:.2f}"
        print(
            f"| {name} | {e['theta_e']:.1f} | {e['omega']:.2f} | {e['theta_e_hold']:.2f} | {e['omega_hold']:.2f} "
            f"| {guess} | {time.perf_counter() - t0:.0f} |"
        )


if __name__ == "__main__":
    main()
