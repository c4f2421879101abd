"""`make bench`: one report, every ratio measured side by side in this one run, on this machine.

    python benchmarks/report.py                         # ~5 min on a 2-core CPU
    python benchmarks/report.py --quick                 # short timings, no learning race (~2 min)
    python benchmarks/report.py --csv docs/bench.csv --markdown

Rows, each fishrl's number beside a peer's and their ratio:
- physics: fish-steps/s (one RK4 step of 0.01 s) at B = 1, 64, 4096 against MuJoCo's Swimmer-v5
  model stepped (`mj_step`, also 0.01 s) as many times, B models over the same threads
  (`mujoco.rollout`); and the kernel's GFLOP/s against the cores' FMA peak (physics_flops.py);
- env steps/s through gymnasium (`fishrl/FishYaw-v0` against `Swimmer-v5`) and through TorchRL
  (fishrl's batched env of the hold preset's 16 fish against TorchRL's `GymEnv("Swimmer-v5")`),
  with the simulated seconds each covers per wall second (a fish action holds 0.5 s, a Swimmer
  step 0.04 s);
- the state update (the hold preset's, one thread) and the pixel update (the paper's CNN, all
  threads) in updates/s and GFLOP/s against a float32 matrix multiply on as many threads;
- learning on the same env, reward and wall time: fishrl DDPG (`--preset`, its own settings)
  against Stable-Baselines3's SAC (benchmarks/peers/sb3_sac.py, its defaults) and TorchRL's
  reference DDPG script (benchmarks/peers/torchrl_ddpg, its settings): frames done and the test
  grid's targets held; and fishrl's time to target (card.json's `time_to_target`).

The peers get the wall time fishrl's run took. Prints the table with the machine's description
and writes it to `--csv`; `--markdown` prints it as the table docs/performance.md keeps.
"""

from __future__ import annotations

import argparse
import csv
import json
import logging
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch
from env import timed  # benchmarks/ is on sys.path when a script here runs
from flops import mlp_macs, update_flops
from physics import measure as physics_rate
from physics_flops import fish_step_counts, peak_flops

from fishrl.physics import SimConfig
from fishrl.run.card import host_name

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
BIN = Path(sys.executable).parent
Row = dict[str, object]


def row(section: str, quantity: str, fishrl: float, peer_name: str, peer: float, unit: str) -> Row:
    ratio = fishrl / peer if peer else float("nan")
    return dict(
        section=section, quantity=quantity, fishrl=fishrl, peer=peer_name, peer_value=peer, ratio=ratio, unit=unit
    )


def swimmer_steps_per_s(batch: int, threads: int, seconds: float) -> float:
    """MuJoCo Swimmer-v5's model: `mj_step`s per second, one model (B = 1) or B models stepped 100
    times each by `mujoco.rollout` over `threads` threads."""
    import gymnasium as gym
    import mujoco
    from mujoco import rollout

    model = gym.make("Swimmer-v5").unwrapped.model
    data = mujoco.MjData(model)
    if batch == 1:
        return 100 * timed(lambda: [mujoco.mj_step(model, data) for _ in range(100)], seconds)
    kind = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros((batch, mujoco.mj_stateSize(model, kind)))
    for i in range(batch):
        mujoco.mj_getState(model, data, state[i], kind)
    control = np.random.default_rng(0).uniform(-1, 1, (batch, 100, model.nu))
    datas = [mujoco.MjData(model) for _ in range(threads)]
    with rollout.Rollout(nthread=threads) as runner:
        return batch * 100 * timed(lambda: runner.rollout([model] * batch, datas, state, control), seconds)


def physics_rows(threads: int, seconds: float) -> list[Row]:
    cfg = SimConfig(num_threads=threads)
    rows, counts = [], fish_step_counts()
    for batch in (1, 64, 4096):
        fish = physics_rate(batch, cfg, seconds)["fish_steps_per_s"]
        rows.append(
            row(
                "physics",
                f"steps/s, B={batch}",
                fish,
                "MuJoCo Swimmer-v5 mj_step",
                swimmer_steps_per_s(batch, threads, seconds),
                "steps/s",
            )
        )
        if batch == 4096:
            rows.append(
                row(
                    "physics",
                    "kernel GFLOP/s vs FMA peak, B=4096",
                    fish * counts["total"]["flop"] / 1e9,
                    "float32 FMA peak (header)",
                    peak_flops()[0] / 1e9,
                    "GFLOP/s",
                )
            )
    return rows


def env_rows(seconds: float) -> list[Row]:
    import gymnasium as gym
    from torchrl.envs.libs.gym import GymEnv

    import fishrl.envs  # noqa: F401  (registers the envs)
    from fishrl.envs.factory import make_env

    def gym_rate(env) -> float:
        env.reset(seed=0)
        action = env.action_space.sample()

        def step():
            if any(env.step(action)[2:4]):
                env.reset()

        return timed(step, seconds)

    fish, swimmer = gym_rate(gym.make("fishrl/FishYaw-v0", obs="state")), gym_rate(gym.make("Swimmer-v5"))
    rows = [
        row("env", "gymnasium steps/s, one env", fish, "Swimmer-v5", swimmer, "steps/s"),
        row("env", "gymnasium simulated s per wall s", fish * 0.5, "Swimmer-v5", swimmer * 0.04, "s/s"),
    ]
    batched = make_env(obs={"mode": "state"}, env={"num_envs": 16}, task={"name": "yaw", "terminate_on_target": False})
    swim = GymEnv("Swimmer-v5")

    def torchrl_rate(env, n: int) -> float:
        td = env.reset()

        def step():
            nonlocal td
            td["action"] = env.action_spec.rand()
            _, td = env.step_and_maybe_reset(td)

        return n * timed(step, seconds)

    rows.append(
        row(
            "env",
            "TorchRL env steps/s (fishrl: 16 fish batched)",
            torchrl_rate(batched, 16),
            "GymEnv(Swimmer-v5)",
            torchrl_rate(swim, 1),
            "steps/s",
        )
    )
    return rows


def update_rows(threads: int, seconds: float) -> list[Row]:
    """Updates/s of the hold preset (one thread, compiled) and of the paper's pixel update (all threads)."""
    from hydra import compose, initialize_config_dir

    from fishrl.agents import make_agent
    from fishrl.collect import make_train_env, transition_keys
    from fishrl.config import typed
    from fishrl.replay import make_replay_buffer
    from fishrl.update import make_update

    rows = []
    for experiment, n_threads in (("hold", 1), ("paper", threads)):
        torch.set_num_threads(n_threads)
        with initialize_config_dir(str(REPO / "conf"), version_base=None):
            over = [f"experiment={experiment}", "logger=none", "buffer.size=2048"]
            cfg = typed(compose("train", overrides=over), "train")
        env = make_train_env(**cfg.env_groups())
        agent = make_agent(env, cfg.agent)
        with tempfile.TemporaryDirectory() as tmp:  # the paper's memmap buffer writes its files there
            buffer = make_replay_buffer(cfg.buffer, Path(tmp))
            buffer.extend(env.rollout(8, break_when_any_done=False).reshape(-1).select(*transition_keys(agent)))
            batch = buffer.sample(cfg.agent.batch_size).clone()
        step = make_update(agent, cfg.agent.reward_scale, compile=cfg.agent.compile)
        per_s = timed(lambda step=step, batch=batch: step(batch), seconds, warm=3)
        a, b = torch.randn(1024, 1024), torch.randn(1024, 1024)
        sgemm = 2 * 1024**3 * timed(lambda a=a, b=b: a @ b, seconds / 2, warm=2)
        if experiment == "paper":
            flops = sum(update_flops(cfg.agent.batch_size).values())
        else:
            flops = mlp_update_flops(cfg.agent.batch_size, 11, 2, cfg.agent.actor.hidden, cfg.agent.critic.hidden)
        label = f"{experiment} update ({'state' if experiment == 'hold' else 'pixels'}, {n_threads} thread(s))"
        rows.append(row("update", f"{label}: updates/s", per_s, "", float("nan"), "updates/s"))
        rows.append(
            row(
                "update",
                f"{label}: GFLOP/s vs sgemm",
                per_s * flops / 1e9,
                "sgemm 1024, same threads",
                sgemm / 1e9,
                "GFLOP/s",
            )
        )
    torch.set_num_threads(threads)
    return rows


def mlp_update_flops(batch: int, obs: int, act: int, actor: list[int], critic: list[int]) -> float:
    """FLOPs of one state DDPG update (2 per multiply-add; a backward pass twice its forward): the
    target actor and critic forward, the critic forward + backward, the actor forward, the critic
    on its action forward + backward to the action, the actor backward."""

    pi, q = 2 * mlp_macs([obs, *actor, act]), 2 * mlp_macs([obs + act, *critic, 1])
    return float(batch * (pi + q + 3 * q + pi + 3 * q + 2 * pi))


def fishrl_run(preset: str, seed: int, out: Path) -> dict:
    """fishrl-train on `preset` as a user runs it, then its kept policy on the test grid."""
    from fishrl.eval.metrics import targets_met, yaw_grid_summary
    from fishrl.eval.policies import policy_from_checkpoint
    from fishrl.eval.suites import yaw_grid

    cmd = [
        str(BIN / "fishrl-train"),
        f"experiment={preset}",
        f"seed={seed}",
        "progress_bar=false",
        f"hydra.run.dir={out}",
    ]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    card = json.loads((out / "card.json").read_text())
    best = out / "checkpoints" / "policy_best.pt"
    policy, obs = policy_from_checkpoint(best if best.exists() else out / "checkpoints" / "policy.pt")
    table, _ = yaw_grid(policy, obs_mode=obs, duration_s=60.0)
    summary = yaw_grid_summary(table)
    met = float(targets_met(summary, len(table)))
    return {
        "peer": f"fishrl {preset}",
        "frames": card["frames"],
        "wall_s": card["wall_s"],
        **summary,
        "targets_met": met,
        "time_to_target": card.get("time_to_target"),
    }


def peer_run(name: str, seconds: float, out: Path) -> dict:
    """A peer (benchmarks/peers/) for `seconds` of learning on the hold env, then its test grid."""
    if name == "sb3_sac":
        cmd = [sys.executable, str(HERE / "peers" / "sb3_sac.py"), "--seconds", str(seconds), "--out", str(out)]
    else:
        cmd = [
            sys.executable,
            str(HERE / "peers" / "torchrl_ddpg" / "ddpg.py"),
            f"collector.max_seconds={seconds}",
            f"result={out}",
            f"hydra.run.dir={out.parent / 'torchrl_ddpg'}",
        ]
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=out.parent)
    return json.loads(out.read_text())


def learning_rows(preset: str, seed: int) -> list[Row]:
    with tempfile.TemporaryDirectory() as tmp:
        ours = fishrl_run(preset, seed, Path(tmp) / "fishrl")
        budget = float(ours["wall_s"])
        peers = [peer_run(name, budget, Path(tmp) / f"{name}.json") for name in ("sb3_sac", "torchrl_ddpg")]
    rows = []
    for peer in peers:
        frames = (ours["frames"], peer["peer"], peer["frames"])
        rows.append(row("learning", f"frames in {budget:.0f} s", *frames, "frames"))
        rows.append(
            row(
                "learning",
                "test grid: held within 5 deg (of 36)",
                ours["held_5deg_last"],
                peer["peer"],
                peer["held_5deg_last"],
                "targets",
            )
        )
    reached = ours.get("time_to_target") or {}
    rows.append(
        row(
            "learning",
            f"{preset}: wall s to the first validation meeting the targets",
            reached.get("wall_s", float("nan")),
            "",
            float("nan"),
            "s",
        )
    )
    rows.append(
        row(
            "learning",
            f"{preset}: kept policy meets the hold targets on the test grid",
            ours["targets_met"],
            "",
            float("nan"),
            "1 = yes",
        )
    )
    return rows


def machine() -> str:
    """The machine and software in one line, and how its peak was taken (physics_flops.peak_flops)."""
    where = f"{host_name()}; python {sys.version.split()[0]}, torch {torch.__version__}, {time.strftime('%Y-%m-%d')}"
    return f"{where}\n# peak: {peak_flops()[1]}"


def show(rows: list[Row], markdown: bool) -> str:
    def fmt(x) -> str:
        return "" if isinstance(x, float) and np.isnan(x) else f"{x:,.3g}" if isinstance(x, float) else str(x)

    head = ["section", "quantity", "fishrl", "peer", "peer_value", "ratio", "unit"]
    cells = [[fmt(r[k]) for k in head] for r in rows]
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        return "\n".join(lines + ["| " + " | ".join(c) + " |" for c in cells])
    widths = [max(len(h), *(len(c[i]) for c in cells)) for i, h in enumerate(head)]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(line, widths)) for line in [head, *cells])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=2.0, help="timing per throughput row")
    parser.add_argument("--threads", type=int, default=len(os.sched_getaffinity(0)))
    parser.add_argument("--preset", default="hold_fast", help="fishrl's preset in the learning race")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="0.3 s timings and no learning race")
    parser.add_argument("--csv", default=str(REPO / "outputs" / "bench" / "bench.csv"))
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    args = parser.parse_args()
    seconds = 0.3 if args.quick else args.seconds
    torch.set_num_threads(args.threads)
    logging.getLogger("torchrl").setLevel(logging.WARNING)  # its buffers' INFO lines between the rows
    print(f"# {machine()}", flush=True)
    rows = physics_rows(args.threads, seconds) + env_rows(seconds) + update_rows(args.threads, seconds)
    if not args.quick:
        rows += learning_rows(args.preset, args.seed)
    path = Path(args.csv)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        f.write(f"# generated by benchmarks/report.py (make bench) on {machine()}\n")
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(show(rows, args.markdown))
    print(f"written: {path}")


if __name__ == "__main__":
    main()
