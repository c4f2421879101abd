"""Resident memory of a pixel replay buffer, each image stored once (`fishrl/replay.py`)
or twice (TorchRL's storage, `buffer.frames_once=false`), and the cost of a draw from each.

    python benchmarks/buffer_memory.py --frames 500000                 # the frame-once buffer
    python benchmarks/buffer_memory.py --frames 100000 --kind torchrl  # the same, two images a row
    python benchmarks/buffer_memory.py --frames 45000 --capacity 60000 --checkpoint /tmp/ckpt
                                # + the RAM a checkpoint of it and a restore from it take

Fills the buffer with `--frames` transitions shaped like `hold_pixels`' (16 fish, 2 steps a
batch, 128 x 128 uint8 images, 60 s = 120-step episodes, the vectors of obs=pixels) and reports
the process's resident set (VmRSS) before and after, per transition, and the ms of a 128-draw.
Ends with lines `key=value`.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import torch
from tensordict import TensorDict

from fishrl.replay import FrameOnceBuffer, RowGatherTensorStorage
from fishrl.train import keep_freed_memory


def status_bytes(key: str) -> int:
    """A /proc/self/status line in bytes: VmHWM (peak RSS), RssAnon (anonymous memory), ..."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024
    raise RuntimeError(f"no {key} in /proc/self/status")


def checkpoint_ram(buffer: FrameOnceBuffer, capacity: int, where: Path) -> None:
    """Save the buffer as a training checkpoint does (the peak RSS the save adds), then restore it
    as a resume does, in a fresh process (`--restore`): this one's freed memory would hide a copy."""
    from fishrl.run.checkpoint import save_buffer

    where.mkdir(parents=True, exist_ok=True)
    Path("/proc/self/clear_refs").write_text("5")  # resets VmHWM to the current RSS
    base = status_bytes("VmRSS")
    t0 = time.perf_counter()
    save_buffer(where, buffer, len(buffer))
    print(f"save_s={time.perf_counter() - t0:.1f}")
    print(f"save_peak_extra_gb={(status_bytes('VmHWM') - base) / 1e9:.3f}", flush=True)
    sizes = ["--frames", str(len(buffer)), "--capacity", str(capacity)]
    subprocess.run([sys.executable, __file__, "--restore", str(where), *sizes], check=True)


def restore_ram(where: Path, frames: int, capacity: int) -> None:
    """The anonymous memory a resume's restore adds once it has copied the images in (the file's
    own pages, page cache the kernel can drop, are not counted)."""
    from fishrl.run.checkpoint import load_buffer

    keep_freed_memory()  # as fishrl-train does, before it restores
    restored = FrameOnceBuffer(capacity)
    copy_in, grew = restored.load_state_dict, []
    start = status_bytes("RssAnon")

    def measured(state: dict) -> None:
        copy_in(state)
        grew.append(status_bytes("RssAnon") - start)

    restored.load_state_dict = measured  # type: ignore[method-assign]
    assert load_buffer(where, restored, frames), "the buffer was not restored"
    print(f"restore_anon_extra_gb={grew[0] / 1e9:.3f}")


def batches(n_frames: int, fish: int = 16, steps: int = 2, size: int = 128, episode: int = 120):
    """Collector-like [fish, time] batches: step t's next image is step t + 1's image, except at
    each fish's episode end (a fresh image); the images are cheap patterns, distinct per step."""
    pattern = torch.randint(0, 255, (fish, 1, size, size), dtype=torch.uint8)
    t = 0

    def image(k: int) -> torch.Tensor:
        return pattern + k  # uint8 wraps: distinct from the images around it

    for _ in range(n_frames // (fish * steps)):
        obs = torch.stack([image(t + s) for s in range(steps)], 1)
        nxt = torch.stack([image(t + s + 1) for s in range(steps)], 1)
        for s in range(steps):
            if (t + s + 1) % episode == 0:
                nxt[:, s] = image(t + s + 101)  # the terminal image; the reset image follows
        t += steps
        if t % episode == 0:
            pattern = torch.randint(0, 255, (fish, 1, size, size), dtype=torch.uint8)
        vec = {"observation": torch.zeros(fish, steps, 7), "state": torch.zeros(fish, steps, 11)}
        nvec = {**vec, "reward": torch.zeros(fish, steps, 1), "done": torch.zeros(fish, steps, 1, dtype=torch.bool)}
        nvec["terminated"] = nvec["done"].clone()
        yield TensorDict(
            {"pixels": obs, "action": torch.zeros(fish, steps, 2), **vec, "next": {"pixels": nxt, **nvec}},
            [fish, steps],
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--frames", type=int, default=500_000)
    parser.add_argument("--kind", choices=["frame_once", "torchrl"], default="frame_once")
    parser.add_argument("--capacity", type=int, default=None, help="the buffer's slots (default: --frames, full)")
    parser.add_argument("--checkpoint", type=Path, default=None, help="a folder: also save and restore it there")
    parser.add_argument("--restore", type=Path, default=None, help=argparse.SUPPRESS)  # checkpoint_ram's child
    args = parser.parse_args()
    capacity = args.capacity or args.frames
    if args.restore:
        return restore_ram(args.restore, args.frames, capacity)
    if capacity < args.frames or (args.checkpoint and args.kind != "frame_once"):
        parser.error("--capacity must be >= --frames, and --checkpoint measures the frame-once buffer only")
    torch.set_num_threads(1)
    keep_freed_memory()  # as fishrl-train does: a draw's 2 MB of images reuses freed memory
    before = status_bytes("VmRSS")
    if args.kind == "frame_once":
        buffer = FrameOnceBuffer(capacity)
        extend = buffer.extend
    else:
        from torchrl.data import TensorDictReplayBuffer
        from torchrl.data.replay_buffers.samplers import RandomSampler

        buffer = TensorDictReplayBuffer(storage=RowGatherTensorStorage(capacity), sampler=RandomSampler())
        extend = lambda td: buffer.extend(td.reshape(-1))  # noqa: E731
    t0 = time.perf_counter()
    for data in batches(args.frames):
        extend(data)
    fill_s = time.perf_counter() - t0
    after = status_bytes("VmRSS")
    buffer.sample(128)
    t0 = time.perf_counter()
    for _ in range(200):
        buffer.sample(128)
    draw_ms = (time.perf_counter() - t0) / 200 * 1e3
    print(f"kind={args.kind}")
    print(f"transitions={len(buffer)}")
    if isinstance(buffer, FrameOnceBuffer):
        print(f"own_images={buffer.own_count}")
    print(f"rss_before_gb={before / 1e9:.3f}")
    print(f"rss_after_gb={after / 1e9:.3f}")
    print(f"buffer_gb={(after - before) / 1e9:.3f}")
    print(f"bytes_per_transition={(after - before) / len(buffer):.0f}")
    print(f"fill_s={fill_s:.1f}")
    print(f"draw_128_ms={draw_ms:.3f}")
    if args.checkpoint:
        assert isinstance(buffer, FrameOnceBuffer)
        checkpoint_ram(buffer, capacity, args.checkpoint)


if __name__ == "__main__":
    main()
