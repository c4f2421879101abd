"""Replay draws: ms per `buffer.sample(batch)` of an experiment's transitions, TorchRL's storage
against ours (`fishrl.collect`, which gathers rows with `index_select`).

    python benchmarks/buffer.py                                  # paper_yaw: pixels, memmap
    python benchmarks/buffer.py --experiment fast_yaw_pixels --storage memory

Fills a buffer with `--fill` transitions collected by the experiment's env (random actions), then
times `--n` draws of `agent.batch_size` from each storage, interleaved. Ends with lines
`storage=<name> ms_per_draw=<x>`.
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
from fishrl.collect import make_replay_buffer, make_train_env, transition_keys
from fishrl.configs import typed

CONF = Path(__file__).resolve().parents[1] / "conf"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiment", default="paper_yaw")
    parser.add_argument("--storage", choices=["memory", "memmap"], default=None, help="default: the experiment's")
    parser.add_argument("--size", type=int, default=50_000, help="buffer capacity")
    parser.add_argument("--fill", type=int, default=2_000)
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    overrides = [f"experiment={args.experiment}", f"buffer.size={args.size}", "env.num_envs=1"]
    if args.storage:
        overrides.append(f"buffer={args.storage}")
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = typed(compose("train", overrides=overrides), "train")
    env = make_train_env(cfg)
    keys = transition_keys(make_agent(env, cfg.agent, "cpu"))
    data = env.rollout(args.fill, break_when_any_done=False).reshape(-1).select(*keys)
    with tempfile.TemporaryDirectory() as tmp:
        theirs = (
            LazyMemmapStorage(args.size, scratch_dir=Path(tmp) / "theirs")
            if cfg.buffer.storage == "memmap"
            else LazyTensorStorage(args.size)
        )
        buffers = {
            "torchrl": TensorDictReplayBuffer(storage=theirs, sampler=RandomSampler()),
            "fishrl": make_replay_buffer(cfg.buffer, Path(tmp) / "ours"),
        }
        times = dict.fromkeys(buffers, 0.0)
        for buffer in buffers.values():
            buffer.extend(data)
            buffer.sample(cfg.agent.batch_size)
        for _ in range(args.n):
            for name, buffer in buffers.items():
                t = time.perf_counter()
                buffer.sample(cfg.agent.batch_size)
                times[name] += time.perf_counter() - t
    print(
        f"{args.experiment}: {cfg.buffer.storage} storage, batch {cfg.agent.batch_size}, {len(data)} transitions of "
        f"keys {sorted(map(str, data.keys(True, True)))}, {args.threads} thread(s)"
    )
    for name, total in times.items():
        print(f"storage={name} ms_per_draw={total / args.n * 1e3:.3f}")


if __name__ == "__main__":
    main()
