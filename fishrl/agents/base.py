"""What every agent is made of (DDPG, TD3, SAC): the pieces the training loop, the update, the
checkpoints and the evaluation use, and the builders they share (critic, exploration noise, Adam).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules import AdditiveGaussianModule, OrnsteinUhlenbeckProcessModule, ValueOperator
from torchrl.objectives import LossModule, SoftUpdate

from fishrl.agents.networks import CriticNet, PolicySpec
from fishrl.config import AgentConfig, ExplorationConfig


@dataclass
class Agent:
    """One algorithm's parts. `actor` is the deterministic policy (evaluation, validation,
    checkpoints); the collector acts with `exploration_policy` (the actor plus `noise`, or SAC's
    sampling actor on the same weights). `optimizers`: "critic", "actor" and, for SAC, "alpha",
    in the order the update applies them."""

    algorithm: str
    actor: TensorDictModule
    critic: ValueOperator
    exploration_policy: TensorDictModule
    noise: nn.Module | None
    loss: LossModule
    target_updater: SoftUpdate
    optimizers: Mapping[str, torch.optim.Optimizer]
    spec: PolicySpec
    policy_delay: int = 1
    """Critic updates per actor (and target) update: TD3's delay; 1 for DDPG and SAC."""

    @property
    def optim_actor(self) -> torch.optim.Optimizer:
        return self.optimizers["actor"]

    @property
    def optim_critic(self) -> torch.optim.Optimizer:
        return self.optimizers["critic"]


def make_critic(env, cfg: AgentConfig, device: str) -> ValueOperator:
    """Q(critic input, action), reading `agent.critic.input` from the transition."""
    key = cfg.critic.input
    return ValueOperator(CriticNet(env.observation_spec[key].shape[-1], cfg.critic), in_keys=[key, "action"]).to(device)


def make_noise(env, cfg: ExplorationConfig, device: str) -> nn.Module:
    """TorchRL's exploration module for `cfg.process`, kept inside +-V_max (`safe`): sigma =
    sqrt(variance) volts, its scale annealed linearly eps_init -> eps_end over annealing_frames."""
    spec = env.action_spec.clone().to(device)
    sigma, steps = float(cfg.variance) ** 0.5, max(1, cfg.annealing_frames)
    if cfg.process == "gaussian":
        noise = AdditiveGaussianModule(
            spec, sigma_init=float(cfg.eps_init), sigma_end=float(cfg.eps_end), annealing_num_steps=steps, std=sigma
        )
    else:
        noise = OrnsteinUhlenbeckProcessModule(
            spec=spec,
            sigma=sigma,
            theta=cfg.theta,
            dt=cfg.dt,
            eps_init=cfg.eps_init,
            eps_end=cfg.eps_end,
            annealing_num_steps=steps,
            safe=True,
        )
    return noise.to(device)


def noise_scale_buffers(noise: nn.Module) -> dict[str, Any]:
    """The noise module's start and end scale under the exploration config's names (OU calls them
    eps_init and eps_end, TorchRL's Gaussian module sigma_init and sigma_end)."""
    if isinstance(noise, AdditiveGaussianModule):
        return {"eps_init": noise.sigma_init, "eps_end": noise.sigma_end}
    return {"eps_init": noise.eps_init, "eps_end": noise.eps_end}


def adam(params, lr: float, weight_decay: float) -> torch.optim.Adam:
    return torch.optim.Adam(list(params), lr=lr, weight_decay=weight_decay)


def init_lazy(env, device: str, *modules) -> None:
    """Run each module once on a fake batch (shapes, and TorchRL's lazy parts)."""
    td = env.fake_tensordict().to(device)
    for module in modules:
        module(td)
