"""Policies for the suites: a checkpoint, an actor module, or the classical heading controller."""

from __future__ import annotations

import torch
from tensordict import TensorDict

from fishrl.config import StrokeControllerConfig
from fishrl.eval.rollout import Policy


def baseline_policy(cfg: StrokeControllerConfig | None = None, **kwargs) -> Policy:
    """The classical heading controller as a `Policy` (gains from `cfg`, or keyword arguments)."""
    import dataclasses

    from fishrl.controllers import StrokeHeadingController

    controller = StrokeHeadingController(**{**(dataclasses.asdict(cfg) if cfg else {}), **kwargs})

    def policy(td: TensorDict) -> torch.Tensor:
        return controller(td["observation"])

    policy.reset = controller.reset
    return policy


def actor_policy(actor) -> Policy:
    """The actor module (TorchRL TensorDictModule) as a `Policy`, without writing into the caller's TensorDict."""

    device = next(actor.parameters()).device  # the env's tensors are on the CPU

    def policy(td: TensorDict) -> torch.Tensor:
        return actor(td.clone(False).to(device))["action"].cpu()

    return policy


def policy_from_checkpoint(path) -> tuple[Policy, str]:
    """A deterministic policy from `policy.pt` (or a run directory), loaded once, and the obs mode it
    needs; the policy carries its `spec`, which every suite checks against its env's specs."""
    from pathlib import Path

    from fishrl.agents.checkpoint import load_policy

    path = Path(path)
    if path.is_dir():
        path = path / "checkpoints" / "policy.pt"
    actor, spec, _ = load_policy(path)
    policy = actor_policy(actor)
    policy.spec, policy.path = spec, path
    return policy, spec.obs_mode
