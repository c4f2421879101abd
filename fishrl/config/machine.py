"""What the machine a run runs on has: the device (`resolve_device`: `auto`, or a GPU that must be
there, `device_name`), a GPU's memory, and `check_memory`, which refuses an estimate beyond this
machine's RAM or the GPU's. These read torch.cuda and the machine and take plain values; the
checks that weigh a whole config against them are `fishrl.run.preflight`'s."""

from __future__ import annotations

from fishrl.errors import ConfigError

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


def device_name(device: str) -> str:
    """A resolved device as a run card records it: `cpu`, or `cuda:0 (NVIDIA H100 80GB HBM3)`."""
    if not device.startswith("cuda"):
        return device
    import torch

    index = cuda_index(device)
    return f"cuda:{index} ({torch.cuda.get_device_name(index)})"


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
