"""The pixel update's arithmetic beside what this machine's cores can do.

Counts the floating-point work of one `experiment=paper` (formerly paper_yaw) DDPG update from the
network shapes (Table 1: an 8x8 stride-2 convolution with 8 filters on 128 x 128, max-pool 4, MLP
300 x 400; the critic an MLP 300 x 400 on the 11-entry state and the action), measures a float32
matrix multiply (the machine's attainable rate) and the update's convolution work alone, and
prints the ratios:

    python benchmarks/flops.py [--threads 2] [--batch 128] [--updates_per_s 10.7]

`--updates_per_s` is the measured rate to put beside the arithmetic (benchmarks/train.py prints it).
"""

from __future__ import annotations

import argparse

import torch
from torch import nn
from update import ms_per_call  # benchmarks/ is on sys.path when a script here runs


def mlp_macs(sizes: list[int]) -> int:
    return sum(a * b for a, b in zip(sizes[:-1], sizes[1:]))


def update_flops(batch: int, image: int = 128, kernel: int = 8, stride: int = 2, channels: int = 8, pool: int = 4):
    """FLOPs (2 per multiply-add) of one DDPG update, by part. Backward passes cost twice their
    forward (gradients of the inputs and of the weights), the convolution's once (its input is the
    image: only the weight gradient is needed)."""
    out = (image - kernel) // stride + 1
    conv = 2 * out * out * channels * kernel * kernel
    features = channels * (out // pool) ** 2
    actor_mlp = 2 * mlp_macs([features + 7, 300, 400, 2])
    critic = 2 * mlp_macs([11 + 2, 300, 400, 1])
    parts = {
        "target actor on s' (conv + MLP forward)": conv + actor_mlp,
        "target critic on (s', a')": critic,
        "critic on (s, a): forward + backward": 3 * critic,
        "actor on s (conv + MLP forward)": conv + actor_mlp,
        "critic on (s, actor(s)): forward + backward to the action": 3 * critic,
        "actor MLP backward": 2 * actor_mlp,
        "convolution weight gradient": conv,
    }
    return {k: v * batch for k, v in parts.items()}


def time_it(fn, n: int) -> float:
    """Seconds per call (update.py's `ms_per_call`, warm-up included)."""
    return ms_per_call(fn, n, warm=3) / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--batch", type=int, default=128)
    parser.add_argument("--updates_per_s", type=float, default=None, help="measured experiment=paper updates/s")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)

    parts = update_flops(args.batch)
    total = sum(parts.values())
    print(f"experiment=paper update, batch {args.batch}: {total / 1e9:.2f} GFLOP")
    for name, f in parts.items():
        print(f"  {name:58s} {f / 1e9:6.3f} GFLOP ({100 * f / total:4.1f} %)")

    a, b = torch.randn(2048, 2048), torch.randn(2048, 2048)
    sgemm = 2 * 2048**3 / time_it(lambda: a @ b, 10)
    print(f"sgemm 2048 x 2048, {args.threads} threads: {sgemm / 1e9:.0f} GFLOP/s")

    conv = nn.Conv2d(1, 8, 8, stride=2).to(memory_format=torch.channels_last)
    x = torch.rand(args.batch, 1, 128, 128).contiguous(memory_format=torch.channels_last)
    x2 = torch.rand_like(x)

    def conv_work():  # the update's convolution: forward on s and s', weight gradient on s
        with torch.no_grad():
            conv(x2)
        conv.zero_grad(set_to_none=True)
        conv(x).sum().backward()

    t_conv = time_it(conv_work, 10)
    out = (128 - 8) // 2 + 1
    conv_flops = 3 * 2 * out * out * 8 * 64 * args.batch  # two forwards and the weight gradient
    print(
        f"convolution alone (2 forwards + weight gradient): {1e3 * t_conv:.1f} ms, "
        f"{conv_flops / t_conv / 1e9:.0f} GFLOP/s = {100 * conv_flops / t_conv / sgemm:.0f} % of sgemm"
    )
    if args.updates_per_s:
        rate = total * args.updates_per_s
        print(
            f"at {args.updates_per_s:.1f} updates/s the update runs at {rate / 1e9:.0f} GFLOP/s = "
            f"{100 * rate / sgemm:.0f} % of sgemm; 30 updates/s needs {30 * total / 1e9:.0f} GFLOP/s "
            f"({100 * 30 * total / sgemm:.0f} % of sgemm)"
        )


if __name__ == "__main__":
    main()
