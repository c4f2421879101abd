"""One DDPG update in isolation: ms per update for the ways of running it (fast_yaw's agent).

    python benchmarks/update.py                      # fast_yaw: 64 x 64 networks, batch 128
    python benchmarks/update.py agent.actor.hidden=[300,400] agent.critic.hidden=[300,400]
    python benchmarks/update.py --experiment paper --threads 2 --eager-only --n 20
    python benchmarks/update.py --experiment ablations/yaw_hold --algorithms ddpg,td3,sac   # compiled, per algorithm

- textbook: `DDPGLoss` -> `.backward()` -> two `Adam.step()` -> `SoftUpdate.step()`, eager;
- textbook, compiled: the same with loss + backward + Adam in `torch.compile` and the SoftUpdate
  compiled on its own (fishrl before the one-graph update: several graphs, default guards);
- make_update, eager / compiled: `fishrl.update.make_update` (one graph, tensor-only guards);
- the replay draw: `buffer.sample(128)` per update vs one draw of 32 x 128 split into 32 batches;
- with `--algorithms`: only make_update, compiled, for each algorithm (TD3: the mean over its
  critic-only and full updates).

Ends with `variant=<name> ms_per_update=<x>` lines. One torch thread unless `--threads`.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir

from fishrl.agents import make_agent
from fishrl.agents.ddpg import make_ddpg_agent
from fishrl.collect import make_train_env, transition_keys
from fishrl.config import typed
from fishrl.replay import make_replay_buffer
from fishrl.train import keep_freed_memory
from fishrl.update import make_update

CONF = Path(__file__).resolve().parents[1] / "conf"


def ms_per_call(fn, n: int, warm: int = 5) -> float:
    for _ in range(warm):
        fn()
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n * 1e3


def textbook_step(agent, reward_scale: float):
    def step(batch):
        batch = batch.clone(False)
        batch.set(("next", "reward"), batch.get(("next", "reward")) * reward_scale)
        td = agent.loss(batch)
        agent.optim_critic.zero_grad(set_to_none=True)
        agent.optim_actor.zero_grad(set_to_none=True)
        (td["loss_actor"] + td["loss_value"]).backward()
        agent.optim_critic.step()
        agent.optim_actor.step()
        return torch.stack([td["loss_actor"].detach(), td["loss_value"].detach()])

    return step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiment", default="fast_yaw")
    parser.add_argument("--n", type=int, default=300, help="timed updates per variant")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--eager-only", action="store_true", help="skip the two compiled variants")
    parser.add_argument("--algorithms", default="", help="comma list (ddpg,td3,sac): compiled make_update of each")
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    keep_freed_memory()  # as fishrl-train does
    if args.algorithms:
        return per_algorithm(args)
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        over = [
            f"experiment={args.experiment}",
            "logger=none",
            "buffer=memory",
            "buffer.size=5000",
            *args.overrides,
        ]
        cfg = typed(compose("train", overrides=over), "train")
    env = make_train_env(**cfg.env_groups())
    agent_cfg = cfg.agent
    batch_size = agent_cfg.batch_size

    def fresh():
        torch.manual_seed(0)
        return make_ddpg_agent(env, agent_cfg)

    buffer = make_replay_buffer(cfg.buffer, Path("."))
    rollout = env.rollout(max(1, 1024 // env.batch_size.numel()), break_when_any_done=False)
    buffer.extend(rollout.reshape(-1).select(*transition_keys(fresh())))
    batch = buffer.sample(batch_size)
    scale = agent_cfg.reward_scale
    rows = {}

    agent = fresh()
    step = textbook_step(agent, scale)
    rows["textbook"] = ms_per_call(lambda: (step(batch), agent.target_updater.step()), args.n)

    if not args.eager_only:
        agent = fresh()
        step, soft = torch.compile(textbook_step(agent, scale)), torch.compile(agent.target_updater.step)
        rows["textbook, compiled"] = ms_per_call(lambda: (step(batch), soft()), args.n)

    agent = fresh()
    step = make_update(agent, scale, compile=False)
    rows["make_update, eager"] = ms_per_call(lambda: step(batch), args.n)

    compile_s = float("nan")
    if not args.eager_only:
        agent = fresh()
        step = make_update(agent, scale, compile=True)
        t = time.perf_counter()
        step(batch)
        compile_s = time.perf_counter() - t
        rows["make_update, compiled"] = ms_per_call(lambda: step(batch), args.n)

    rows["sample, per update"] = ms_per_call(lambda: buffer.sample(batch_size), args.n)
    rows["sample, one 32 x 128 draw per 32 updates"] = (
        ms_per_call(lambda: buffer.sample(32 * batch_size).reshape(32, batch_size).unbind(0), max(1, args.n // 32)) / 32
    )

    width = max(map(len, rows))
    print(f"{args.experiment}: batch {batch_size}, threads {args.threads}, compile of make_update {compile_s:.0f} s")
    for name, ms in rows.items():
        print(f"{name:<{width}}  {ms:7.3f} ms")
    for name, ms in rows.items():
        print(f"variant={name.replace(' ', '_').replace(',', '')} ms_per_update={ms:.3f}")


def per_algorithm(args) -> None:
    """ms per compiled update of each algorithm on the same batch (`--algorithms`)."""
    rows, compile_s = {}, {}
    for algorithm in args.algorithms.split(","):
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            over = [
                f"experiment={args.experiment}",
                f"agent={algorithm}",
                "logger=none",
                "buffer.size=5000",
            ]
            cfg = typed(compose("train", overrides=over + list(args.overrides)), "train")
        env = make_train_env(**cfg.env_groups())
        torch.manual_seed(0)
        agent = make_agent(env, cfg.agent)
        buffer = make_replay_buffer(cfg.buffer, Path("."))
        rollout = env.rollout(max(1, 1024 // env.batch_size.numel()), break_when_any_done=False)
        buffer.extend(rollout.reshape(-1).select(*transition_keys(agent)))
        batch = buffer.sample(cfg.agent.batch_size)
        step = make_update(agent, cfg.agent.reward_scale, compile=True)
        t = time.perf_counter()
        step(batch), step(batch)  # TD3: both of its graphs
        compile_s[algorithm] = time.perf_counter() - t
        rows[algorithm] = ms_per_call(lambda step=step, batch=batch: step(batch), args.n, warm=10)
    print(f"{args.experiment}: batch {cfg.agent.batch_size}, threads {args.threads}, compiled make_update")
    for name, ms in rows.items():
        print(f"{name:<6} {ms:7.3f} ms per update   (compile {compile_s[name]:.0f} s)")
    for name, ms in rows.items():
        print(f"variant=make_update_compiled_{name} ms_per_update={ms:.3f}")


if __name__ == "__main__":
    main()
