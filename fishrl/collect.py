"""Collection for training: the transformed env, TorchRL's collector, the replay buffer, what a
transition keeps, and the statistics of a collected batch."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import torch
from tensordict import TensorDict, is_tensor_collection
from torchrl.collectors import Collector
from torchrl.data import LazyMemmapStorage, LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import RandomSampler
from torchrl.envs import Compose, InitTracker, RewardSum, StepCounter, TransformedEnv

from fishrl.agents.base import Agent
from fishrl.config import BufferConfig, CollectorConfig, TrainConfig
from fishrl.envs.factory import make_env
from fishrl.frame_buffer import FrameOnceBuffer
from fishrl.reward import TERMS


def make_train_env(cfg: TrainConfig) -> TransformedEnv:
    env = make_env(cfg.fish, cfg.sim, cfg.task, cfg.reward, cfg.obs, cfg.env)
    return TransformedEnv(env, Compose(InitTracker(), StepCounter(), RewardSum()))


class _RowGather:
    """Draws a batch with `index_select` on each stored tensor instead of advanced indexing: the
    same values, but torch's advanced indexing copies a batch of uint8 images element by element
    (~3 ms for 128 images of 128 x 128 here) where `index_select` copies whole rows (~0.3 ms)."""

    def get(self, index):
        storage = self._storage
        rows = isinstance(index, torch.Tensor) and index.ndim == 1 and index.dtype in (torch.int64, torch.int32)
        if not rows or self.ndim != 1 or not is_tensor_collection(storage):  # anything else: TorchRL's own way
            return super().get(index)
        if not self._is_full:
            storage = storage[: self._len_along_dim0]
        index = index.to(storage.device)
        return storage.apply(lambda x: torch.index_select(x, 0, index), batch_size=index.shape)


class RowGatherTensorStorage(_RowGather, LazyTensorStorage):
    """TorchRL's in-memory storage, drawing batches by rows (`_RowGather`)."""


class RowGatherMemmapStorage(_RowGather, LazyMemmapStorage):
    """TorchRL's on-disk storage, drawing batches by rows (`_RowGather`)."""


def make_replay_buffer(
    cfg: BufferConfig, run_dir: Path, device: str = "cpu", pixels: bool = False
) -> TensorDictReplayBuffer | FrameOnceBuffer:
    """Replay in RAM (on `device`; with `pixels`, each image stored once unless
    `buffer.frames_once=false`) or on disk (memmap; batches are moved to `device` when drawn).
    No batch size of its own: every draw says how many transitions it takes."""
    if pixels and cfg.frames_once and cfg.storage == "memory":
        return FrameOnceBuffer(cfg.size, device=device)
    if cfg.storage == "memmap":
        storage = RowGatherMemmapStorage(
            cfg.size, scratch_dir=cfg.scratch_dir or str(run_dir / "buffer"), existsok=True
        )
        transform = None if device == "cpu" else (lambda td: td.to(device))
        return TensorDictReplayBuffer(storage=storage, sampler=RandomSampler(), transform=transform)
    storage = RowGatherTensorStorage(cfg.size, device=device)
    return TensorDictReplayBuffer(storage=storage, sampler=RandomSampler())


def store(buffer: TensorDictReplayBuffer | FrameOnceBuffer, data: TensorDict) -> None:
    """A collected `[fish, time]` batch into the buffer: as it is for the frame-once buffer (it
    links each step to the one before), as rows for TorchRL's."""
    buffer.extend(data if isinstance(buffer, FrameOnceBuffer) else data.reshape(-1))


def make_collector(cfg: CollectorConfig, env, policy, frames_done: int, device: str = "cpu") -> Collector:
    """TorchRL's collector: the env on the CPU, the policy (and the batches it stores) on `device`.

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
        storing_device=device,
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


def transition_keys(agent: Agent) -> list:
    """What the loss reads from a transition; the rest (info, counters) stays out of the buffer."""
    obs = set(agent.actor.in_keys) | set(k for k in agent.critic.in_keys if k != "action")
    keys = list(obs) + ["action"]
    keys += [("next", k) for k in obs] + [("next", k) for k in ("reward", "done", "terminated")]
    return keys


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
