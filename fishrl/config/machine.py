"""What a training run asks of the machine it runs on: the device (`resolve_device`: `auto`, or a
GPU that must be there) and the memory (`train_memory_bytes`, refused by `check_memory` when it
exceeds this machine's RAM or the GPU's). These read torch.cuda and the machine, not the config
alone; the schema's checks call them before a run folder exists."""

from __future__ import annotations

from typing import Any

from fishrl.errors import ConfigError

TrainConfig = Any  # fishrl.config.train's, which imports this module (no import circle)

DEVICES = ("cpu", "cuda", "auto")


def resolve_device(name: str) -> str:
    """`auto` -> cuda when torch sees a GPU, else cpu; `cuda` without one, or `cuda:N` past the
    last GPU, is refused."""
    import torch

    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device = {name!r} but torch sees no CUDA GPU here; use device=cpu or device=auto.")
    if name.startswith("cuda") and cuda_index(name) >= torch.cuda.device_count():
        gpus = torch.cuda.device_count()
        raise ConfigError(f"device = {name!r} but torch sees {gpus} GPU(s) here: cuda:0 to cuda:{gpus - 1}.")
    return name


def cuda_index(device: str) -> int:
    """The GPU a CUDA device name means: `cuda:N` -> N, `cuda` -> the current one."""
    import torch

    index = torch.device(device).index
    return torch.cuda.current_device() if index is None else index


def run_device(cfg: TrainConfig) -> str:
    """The device a training run uses: `resolve_device(cfg.device)`; distillation's is the CPU."""
    return "cpu" if cfg.distill.teacher is not None else resolve_device(cfg.device)


def device_name(device: str) -> str:
    """A resolved device as a run card records it: `cpu`, or `cuda:0 (NVIDIA H100 80GB HBM3)`."""
    if not device.startswith("cuda"):
        return device
    import torch

    index = cuda_index(device)
    return f"cuda:{index} ({torch.cuda.get_device_name(index)})"


def train_memory_bytes(cfg: TrainConfig, buffer_on_gpu: bool = False) -> dict[str, int]:
    """What a run holds in memory at most, by its largest parts (bytes): the replay buffer (memory
    storage, filled to min(size, total_frames) transitions; a pixel transition holds its image and
    the next; on a GPU all `size` of them, since a GPU commits what the buffer allocates at its
    first batch where the host's untouched pages cost nothing), one collected batch, and the env's
    images (the frame, the previous mask and the overlay per fish)."""
    pixels = cfg.obs.mode == "pixels"
    image = cfg.obs.size**2 if pixels else 0
    transition = 2 * image + 2 * 4 * 32  # uint8 images, float32 vectors and the privileged state
    frame = transition + 4 * 32  # a collected frame also carries its info entries
    held = cfg.buffer.size if buffer_on_gpu else min(cfg.buffer.size, cfg.collector.total_frames)
    if cfg.distill.teacher is not None:  # no replay buffer: the aggregate of labelled frames instead
        d = cfg.distill
        kept = min(d.dataset_size, d.iterations * d.frames_per_iteration)
        return {
            "distillation data (distill.dataset_size)": kept * (image + 4 * 32),
            "collected round (distill.frames_per_iteration)": d.frames_per_iteration * (image + 4 * 32),
            "env images (env.num_envs x obs.size^2)": cfg.env.num_envs * 4 * image,
        }
    a = cfg.agent
    draws = -(-cfg.collector.frames_per_batch * a.utd_ratio // 1)  # updates drawn at once (train.py)
    return {
        "replay buffer (buffer.size)": held * transition if cfg.buffer.storage == "memory" else 0,
        "collected batch (collector.frames_per_batch)": cfg.collector.frames_per_batch * frame,
        "env images (env.num_envs x obs.size^2)": cfg.env.num_envs * 4 * image,
        **network_bytes(cfg),
        "the update's draw (agent.utd_ratio x collector.frames_per_batch)": int(draws * a.batch_size * transition),
    }


def network_bytes(cfg: TrainConfig) -> dict[str, int]:
    """The networks as their configs size them (float32: weights, target copies, gradients and Adam's
    two moments, 5 copies), and one pixel batch's CNN activations (forward and backward): what
    agent.actor.hidden=[60000,60000] or agent.actor.conv_channels=100000 ask for before any allocation."""
    a, vector, state, actions = cfg.agent, 16, 32, 2  # upper bounds of the vectors' widths
    features = 0
    conv = 0
    if cfg.obs.mode == "pixels":
        side = max((cfg.obs.size - a.actor.kernel) // a.actor.stride + 1, 0)
        cells = side // a.actor.pool
        features = a.actor.conv_channels * cells * cells
        conv = a.batch_size * a.actor.conv_channels * side * side * 4 * 3  # output, its gradient, the pooling

    def mlp(width: int, hidden, out: int) -> int:
        sizes = [width, *hidden, out]
        return sum(i * o + o for i, o in zip(sizes, sizes[1:]))

    actor = mlp(vector + features, a.actor.hidden, actions) + a.actor.conv_channels * a.actor.kernel**2
    critics = 1 if a.algorithm == "ddpg" else 2  # TD3 and SAC learn two
    critic = critics * mlp(state + actions, a.critic.hidden, 1)
    return {
        "actor network, targets and Adam (agent.actor.hidden or agent.actor.conv_channels)": 5 * 4 * actor,
        "critic networks, targets and Adam (agent.critic.hidden)": 5 * 4 * critic,
        "CNN activations of an update (agent.batch_size or agent.actor.conv_channels)": conv,
    }


def gpu_memory_bytes(device: str) -> int:
    """The total memory of a CUDA device."""
    import torch

    return int(torch.cuda.get_device_properties(cuda_index(device)).total_memory)


def check_memory(
    parts: dict[str, int], command: str, capacity: int | None = None, where: str = "RAM", whose: str = "this machine's"
) -> None:
    """Refuse a run whose estimate exceeds this machine's physical memory (or the `capacity` bytes
    of `where`: a GPU's), with the figures (as the disk is checked before a write), instead of failing
    in the allocator after the run folder exists."""
    import os

    if capacity is None:
        try:
            capacity = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        except (ValueError, OSError, AttributeError):  # not a POSIX system: nothing to compare with
            return
    total = sum(parts.values())
    if total > capacity:
        largest = max(parts, key=lambda k: parts[k])
        raise ConfigError(
            f"{command} would need ~{total / 2**30:.1f} GiB of {where}, more than {whose} {capacity / 2**30:.1f} GiB "
            f"(the largest part: {largest}, ~{parts[largest] / 2**30:.1f} GiB). Make {largest.split('(')[-1][:-1]} "
            "smaller" + (" or use buffer=memmap (on disk)." if largest.startswith("replay") else ".")
        )
