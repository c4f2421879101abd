"""The off-policy actor-critic learner (DDPG as the paper, TD3, SAC: `agent.algorithm`), in the
shape of TorchRL's sota-implementations: each collected batch goes into the replay buffer, then
`agent.utd_ratio` updates per frame on draws from it (`fishrl.update`), the exploration noise and
learning rates annealed by frames. The env, collector and transitions: `fishrl.collect`; the
buffer: `fishrl.replay`; the networks and losses: `fishrl.agents`.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import torch

from fishrl.agents import make_agent
from fishrl.agents.base import Agent, noise_scale_buffers
from fishrl.collect import Collection
from fishrl.config import AgentConfig, BufferConfig, CollectorConfig, resolve_device
from fishrl.learner import LEARNERS, Learner
from fishrl.replay import make_replay_buffer, tensor_bytes
from fishrl.run.state import TrainState
from fishrl.update import lr_annealer, make_update, update

log = logging.getLogger(__name__)


@LEARNERS.add("rl")
class OffPolicyLearner(Learner):
    """`agent.algorithm` from its own experience: what the checkpoint holds of it is the losses'
    networks and targets, the optimizers and the exploration noise (the buffer in its own file)."""

    reads = ("device", "agent", "buffer", "collector")

    def __init__(
        self, env, run_dir: Path, *, device: str, agent: AgentConfig, buffer: BufferConfig, collector: CollectorConfig
    ) -> None:
        self.env, self.agent_cfg, self.collector_cfg = env, agent, collector
        self.device = resolve_device(device)
        self.agent: Agent = make_agent(env, agent, self.device)
        self.actor, self.spec = self.agent.actor, self.agent.spec
        pixels = "pixels" in env.observation_spec.keys()
        self.buffer = make_replay_buffer(buffer, run_dir, self.device, pixels=pixels)
        self.collection = Collection(  # its batches where the buffer is
            collector,
            env,
            self.agent,
            self.device,
            self.buffer.storage.device,
            agent.n_steps,
            agent.gamma,
        )
        self.keys = self.collection.keys  # what a stored transition holds (the memmap's size on disk)
        self.total = collector.total_frames

    def start(self, state: TrainState) -> None:
        self.collection.start(state.counters["frames"])
        self.anneal_lr = lr_annealer(self.agent, self.agent_cfg)
        self.anneal_lr(state.counters["frames"])
        a = self.agent_cfg
        self.step_fn = make_update(self.agent, a.reward_scale, a.compile, state.counters["updates"])

    def done(self, counters: dict) -> bool:
        c = self.collector_cfg
        enough = c.total_episodes is not None and counters["episodes"] >= c.total_episodes
        return counters["frames"] >= c.total_frames or enough

    def steps(self, state: TrainState, stop) -> Iterator[bool]:
        a, counters, timers, buffer = self.agent_cfg, state.counters, state.timers, self.buffer
        t0 = time.perf_counter()
        for data in self.collection:
            timers["collect"] += time.perf_counter() - t0
            buffer.extend_batch(self.collection.transitions(data))
            counters["frames"] += data.numel()
            counters["iteration"] += 1
            stats = self.collection.stats(data)
            counters["episodes"] += int(stats.get("train/episodes", 0))
            for k, v in stats.items():
                state.pending.setdefault(k, []).append(v)
            t1 = time.perf_counter()
            if counters["frames"] >= self.collector_cfg.init_random_frames and len(buffer) >= a.batch_size:
                state.update_debt += data.numel() * a.utd_ratio
                n = int(state.update_debt)
                state.update_debt -= n
                if n:  # one draw for n updates: the buffer does not change between them (with replacement)
                    batches = buffer.sample(n * a.batch_size).reshape(n, a.batch_size)
                    for i in range(n):
                        for name, value in update(self.step_fn, batches[i]).items():
                            state.pending.setdefault(name, []).append(value)
                        counters["updates"] += 1
                if self.agent.noise is not None:
                    self.agent.noise.step(data.numel())  # type: ignore[operator]  # TorchRL's annealing step()
                self.anneal_lr(counters["frames"])
            self.collection.sync_weights()
            timers["update"] += time.perf_counter() - t1
            yield True
            t0 = time.perf_counter()

    def state_dict(self) -> dict[str, Any]:
        agent = self.agent
        return {
            "loss": agent.loss.state_dict(),
            "optimizers": {name: optim.state_dict() for name, optim in agent.optimizers.items()},
            "noise": agent.noise.state_dict() if agent.noise is not None else {},
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """The checkpoint's networks, optimizers and noise, then the command line's optimizer and
        noise settings on top (`apply_settings`)."""
        agent = self.agent
        agent.loss.load_state_dict(state["loss"])
        for name, optim in agent.optimizers.items():
            optim.load_state_dict(state["optimizers"][name])
        if agent.noise is not None:
            agent.noise.load_state_dict(state["noise"])
        apply_settings(agent, self.agent_cfg)

    def state_bytes(self) -> int:
        return 5 * tensor_bytes(self.agent.loss.state_dict().values())  # nets, targets, Adam's two moments, policy.pt

    def close(self) -> None:
        self.collection.shutdown()


def apply_settings(agent: Agent, cfg: AgentConfig) -> list[str]:
    """After a restore, the command line's optimizer and noise settings win over the checkpoint's
    (learning rates, weight decay, the noise scale's start and end; the annealing progress stays):
    each change is logged and returned. The networks and what they see must match (signature);
    gamma, tau, batch size, sigma and the rest are rebuilt from the config anyway."""
    changed = []
    settings = {
        "actor": {"lr_actor": cfg.lr_actor, "weight_decay": cfg.weight_decay},
        "critic": {"lr_critic": cfg.lr_critic, "weight_decay": cfg.weight_decay},
        "alpha": {"sac.lr_alpha": cfg.sac.lr_alpha},
    }
    for name, optim in agent.optimizers.items():
        for group in optim.param_groups:
            for key, value in settings[name].items():
                group_key = "weight_decay" if key == "weight_decay" else "lr"
                if group_key == "lr" and "initial_lr" in group:  # annealed (update.lr_annealer): its start
                    group_key = "initial_lr"
                if group[group_key] != value:
                    changed.append(f"agent.{key} = {value} (the checkpoint had {group[group_key]})")
                    group[group_key] = value
    scales = noise_scale_buffers(agent.noise) if agent.noise is not None else {}
    for key, buffer in scales.items():
        value = getattr(cfg.exploration, key)
        if float(buffer) != float(torch.tensor(value, dtype=buffer.dtype)):  # 0.1 is 0.100000001 in float32
            changed.append(f"agent.exploration.{key} = {value} (the checkpoint had {float(buffer):g})")
            buffer.fill_(value)
    for change in dict.fromkeys(changed):
        log.warning("resume takes %s from the command line", change)
    return list(dict.fromkeys(changed))
