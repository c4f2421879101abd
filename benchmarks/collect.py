"""What one training iteration costs outside the update: ms per collected frame, per env step,
per exploration-policy call, per replay draw (ours, and TorchRL's own storage on the same
transitions) and per buffer write.

    python benchmarks/collect.py                                 # experiment=paper: one env, pixels, memmap
    python benchmarks/collect.py --experiment fast_yaw --threads 1

Builds the experiment's env, agent, buffer and TorchRL collector as `fishrl-train` does, fills
the buffer with `--fill` frames, then times `--n` calls of each piece. Ends with lines
`piece=<name> ms=<x>`.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir
from torchrl.data import LazyMemmapStorage, LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import RandomSampler

from fishrl.agents import make_agent
from fishrl.collect import make_collector, make_train_env, transition_keys
from fishrl.config import typed
from fishrl.replay import make_replay_buffer

CONF = Path(__file__).resolve().parents[1] / "conf"


def ms(fn, n: int) -> float:
    fn()
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiment", default="paper")
    parser.add_argument("--fill", type=int, default=300)
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--size", type=int, default=50_000, help="buffer capacity")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    overrides = [
        f"experiment={args.experiment}",
        f"buffer.size={args.size}",
        "collector.init_random_frames=0",
    ]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = typed(compose("train", overrides=overrides), "train")
    env = make_train_env(**cfg.env_groups())
    env.set_seed(0)
    agent = make_agent(env, cfg.agent, "cpu")
    keys = transition_keys(agent)
    with tempfile.TemporaryDirectory() as tmp:
        buffer = make_replay_buffer(cfg.buffer, Path(tmp))
        memmap = cfg.buffer.storage == "memmap"
        storage = (
            LazyMemmapStorage(args.size, scratch_dir=Path(tmp) / "torchrl") if memmap else LazyTensorStorage(args.size)
        )
        torchrls = TensorDictReplayBuffer(storage=storage, sampler=RandomSampler())
        frames = iter(make_collector(cfg.collector, env, agent.exploration_policy, 0))
        for _ in range(args.fill):
            data = next(frames)
            transitions = data.reshape(-1).select(*keys)
            buffer.extend(transitions)
            torchrls.extend(transitions)
        td, action = env.reset(), env.action_spec.rand()
        with torch.no_grad():
            pieces = {
                "collector_next_batch": lambda: next(frames),
                "env_step": lambda: env.step(td.set("action", action)),
                "exploration_policy": lambda: agent.exploration_policy(td.clone()),
                "actor": lambda: agent.actor(td.clone()),
                f"replay_draw_{cfg.agent.batch_size}": lambda: buffer.sample(cfg.agent.batch_size),
                f"replay_draw_{cfg.agent.batch_size}_torchrl_storage": lambda: torchrls.sample(cfg.agent.batch_size),
                "buffer_write": lambda: buffer.extend(data.reshape(-1).select(*keys)),
            }
            times = {name: ms(fn, args.n) for name, fn in pieces.items()}
    print(
        f"{args.experiment}: {env.batch_size.numel()} env(s), {cfg.collector.frames_per_batch} frame(s) per batch, "
        f"obs={cfg.obs.key}, {cfg.buffer.storage} buffer, {args.threads} thread(s)"
    )
    for name, value in times.items():
        print(f"piece={name} ms={value:.3f}")


if __name__ == "__main__":
    main()
