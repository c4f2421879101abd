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
    return BaselinePolicy(controller)


class BaselinePolicy:
    """A heading controller on the observation vector; `reset` clears its stroke phase per episode."""

    def __init__(self, controller) -> None:
        self.controller = controller
        self.reset = controller.reset

    def __call__(self, td: TensorDict) -> torch.Tensor:
        return self.controller(td["observation"])


class ActorPolicy:
    """An actor module (TorchRL TensorDictModule) as a `Policy`, without writing into the caller's
    TensorDict; `spec` and `path` are its checkpoint's, when it came from one (the suites check the
    spec against their env). `speed_command` ({"hold": v, "go": v}, from the spec unless given) is
    what a policy trained on commanded speeds is asked for on each suite."""

    def __init__(self, actor, spec=None, path=None, speed_command: dict | None = None, fish: dict | None = None):
        self.actor, self.spec, self.path = actor, spec, path
        self.fish = fish  # the fish it was trained on, where its checkpoint records it
        self.speed_command = speed_command if speed_command is not None else getattr(spec, "speed_command", None)
        self.device = next(actor.parameters()).device  # the env's tensors are on the CPU

    def __call__(self, td: TensorDict) -> torch.Tensor:
        return self.actor(td.clone(False).to(self.device))["action"].cpu()


def actor_policy(actor, speed_command: dict | None = None) -> Policy:
    """The actor module as a `Policy` (`ActorPolicy`)."""
    return ActorPolicy(actor, speed_command=speed_command)


def policy_from_checkpoint(path) -> tuple[Policy, str]:
    """A deterministic policy from a policy checkpoint, or a run directory's kept one (its
    `checkpoints/policy_best.pt`, else the last, `policy.pt`), loaded once, and the obs mode it
    needs; the policy carries its `spec`, which every suite checks against its env's specs."""
    from pathlib import Path

    from fishrl.agents.checkpoint import load_policy

    path = Path(path)
    if path.is_dir():
        kept = path / "checkpoints" / "policy_best.pt"
        path = kept if kept.is_file() else path / "checkpoints" / "policy.pt"
    actor, spec, meta = load_policy(path)
    fish = meta.get("fish") if isinstance(meta.get("fish"), dict) else None
    return ActorPolicy(actor, spec, path, fish=fish), spec.obs_mode


def check_trained_fish(policy: Policy, fish) -> None:
    """Refuse to evaluate a policy on another fish than the one its checkpoint says it was trained
    on (a policy trained with fish=twitchy_damped was scored on Table 1's fish without a word)."""
    import dataclasses
    import json

    from fishrl.errors import ConfigError

    trained = getattr(policy, "fish", None)
    given = json.loads(json.dumps(dataclasses.asdict(fish)))
    changed = (
        [f"fish.{k}: trained {trained.get(k)!r}, given {v!r}" for k, v in given.items() if trained.get(k) != v]
        if trained
        else []
    )
    if changed:
        raise ConfigError(
            f"the policy at {getattr(policy, 'path', '?')} was trained on another fish ({'; '.join(changed[:4])}): "
            "give its fish (fish=<its preset> or those fish.* values), or other_fish=true to evaluate it on this one."
        )
