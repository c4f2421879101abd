"""Collection for training: the transformed env, TorchRL's collector, what a transition keeps, and
the statistics of a collected batch (the replay buffer: `fishrl/replay.py`)."""

from __future__ import annotations

from collections.abc import Callable

import torch
from tensordict import TensorDict
from torchrl.collectors import Collector
from torchrl.data.postprocs import MultiStep
from torchrl.envs import Compose, InitTracker, RewardSum, StepCounter, TransformedEnv

from fishrl.agents.base import Agent
from fishrl.config import CollectorConfig
from fishrl.envs.factory import make_env
from fishrl.reward import TERMS


def make_train_env(fish, sim, task, reward, obs, env) -> TransformedEnv:
    """The batched env of these groups (`TrainConfig.env_groups`), with the episode bookkeeping
    the collector and the statistics read (init flags, step counts, episode returns)."""
    env = make_env(fish, sim, task, reward, obs, env)
    return TransformedEnv(env, Compose(InitTracker(), StepCounter(), RewardSum()))


def make_collector(
    cfg: CollectorConfig,
    env,
    policy,
    frames_done: int,
    device: str = "cpu",
    storing_device: str | torch.device | None = None,
) -> Collector:
    """TorchRL's collector: the env on the CPU, the policy on `device`, its batches on
    `storing_device` (default `device`; the training loop names its buffer's: the CPU for the
    on-disk memmap, whose draws are moved to `device`, so no batch goes to a GPU only to return).

    It yields the same tensordict each time, refilled (`return_same_td`; ~3 % more paper_yaw
    updates/s, where a frame is collected per update): the training loop copies each batch into
    the replay buffer and keeps nothing of it past the iteration."""
    cfg.check_fits(env.batch_size.numel())
    fpb = cfg.frames_per_batch
    # random frames come in whole batches: round up as the collector would, without its warning
    random_frames = -(-max(0, cfg.init_random_frames - frames_done) // fpb) * fpb
    return Collector(
        env,
        policy,
        env_device="cpu",
        policy_device=device,
        storing_device=storing_device or device,
        frames_per_batch=cfg.frames_per_batch,
        total_frames=max(cfg.frames_per_batch, cfg.total_frames - frames_done),
        init_random_frames=random_frames,
        return_same_td=True,
    )


def policy_weight_sync(collector: Collector, policy) -> Callable[[], None]:
    """What to call after each update so the collector acts with the new weights.

    `update_policy_weights_()` copies the policy's weights into the collector's copy (~1.4 ms per
    call with the paper's CNN actor, once per frame in paper_yaw); when the collector acts with the
    very tensors the optimizer updates (same device), that copy is onto itself and is skipped.
    """
    ours = [p.data_ptr() for p in policy.parameters()]
    theirs = [p.data_ptr() for p in collector.policy.parameters()]
    if ours == theirs:
        return lambda: None
    return lambda: collector.update_policy_weights_(TensorDict.from_module(policy))


def transition_keys(agent: Agent, n_steps: int = 1) -> list:
    """What the loss reads from a transition; the rest (info, counters) stays out of the buffer. With
    n-step returns, also how many rewards its target sums (TorchRL's TD0 discounts by gamma^k)."""
    obs = set(agent.actor.in_keys) | set(k for k in agent.critic.in_keys if k != "action")
    keys = list(obs) + ["action"]
    keys += [("next", k) for k in obs] + [("next", k) for k in ("reward", "done", "terminated")]
    return keys + (["steps_to_next_obs"] if n_steps > 1 else [])


class Collection:
    """What the training loop collects with: the keys a transition keeps (`transition_keys`), then,
    from `start(frames_done)`, TorchRL's collector acting with the agent's exploration policy on
    `device`, leaving its batches on `storing_device` (`make_collector`; started after a resume has
    restored the RNGs it draws from), the weight sync
    to call after updates (`policy_weight_sync`), what the buffer stores of a batch (`transitions`)
    and a batch's statistics (`batch_stats`)."""

    def __init__(
        self,
        cfg: CollectorConfig,
        env,
        agent: Agent,
        device: str = "cpu",
        storing_device: str | torch.device | None = None,
        n_steps: int = 1,
        gamma: float = 0.99,
    ) -> None:
        self.cfg, self.env, self.agent, self.device, self.storing_device = cfg, env, agent, device, storing_device
        self.keys = transition_keys(agent, n_steps)
        self.multi_step = MultiStep(gamma, n_steps) if n_steps > 1 else None
        self.collector: Collector | None = None
        self.sync_weights: Callable[[], None] = lambda: None

    def start(self, frames_done: int) -> Collection:
        policy = self.agent.exploration_policy
        self.collector = make_collector(self.cfg, self.env, policy, frames_done, self.device, self.storing_device)
        self.sync_weights = policy_weight_sync(self.collector, policy)
        return self

    def __iter__(self):
        assert self.collector is not None, "Collection.start() first"
        return iter(self.collector)

    def transitions(self, data: TensorDict) -> TensorDict:
        """What the buffer keeps of a collected batch (`keys`); with n-step returns, each reward the
        discounted sum of up to n and its next observation the one that many steps on (MultiStep, on
        a copy: the collector refills the same tensordict, and `stats` reads its one-step rewards)."""
        if self.multi_step is None:
            return data.select(*self.keys)
        out = self.multi_step(data.clone())
        # MultiStep keeps each row's own done flags; the target bootstraps from the step it looks
        # ahead to, so it must stop where that step's episode terminated
        last = torch.arange(data.shape[-1]).expand(data.shape) + out["steps_to_next_obs"].reshape(data.shape) - 1
        for key in ("done", "terminated"):
            flags = data["next", key]
            out["next", key] = flags.gather(-2, last.reshape(flags.shape[:-1] + (1,)).expand(flags.shape))
        return out.select(*self.keys)

    @staticmethod
    def stats(data: TensorDict) -> dict[str, float]:
        return batch_stats(data)

    def shutdown(self) -> None:
        if self.collector is not None:
            self.collector.shutdown()


def batch_stats(data: TensorDict) -> dict[str, float]:
    nxt = data.get("next")
    done = nxt.get("done").squeeze(-1)
    stats = {f"reward/{t}": nxt.get(("info", f"reward_{t}")).mean().item() for t in TERMS}
    stats["train/step_reward"] = nxt.get("reward").mean().item()
    stats["train/physics_faults"] = nxt.get(("info", "physics_fault")).float().sum().item()
    for key in nxt.get("info").keys():
        if key.startswith("fish_"):  # domain randomization: the mean factor drawn, per parameter
            stats[f"fish/{key[5:]}"] = nxt.get(("info", key)).mean().item()
    if done.any():
        stats["train/episode_reward"] = nxt.get("episode_reward")[done].mean().item()
        stats["train/episode_length"] = nxt.get("step_count")[done].float().mean().item()
        # a physics fault terminates its episode too, but as a failure
        success = nxt.get("terminated").squeeze(-1) & ~nxt.get(("info", "physics_fault")).reshape(done.shape)
        stats["train/success"] = success[done].float().mean().item()
        stats["train/episodes"] = float(done.sum().item())
    return stats
