"""TD3 (Fujimoto et al. 2018) from TorchRL's `TD3Loss`: twin critics and the minimum of their
targets, noise on the target policy's action, and the actor and targets updated every
`policy_delay` critic updates (as TorchRL's sota-implementations/td3 does). Networks and
exploration as DDPG's (`agent.exploration.process=gaussian` in agent=td3, TD3's own)."""

from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.objectives import SoftUpdate, TD3Loss, ValueEstimators

from fishrl.agents.base import Agent, adam, init_lazy, make_critic, make_noise
from fishrl.agents.networks import make_actor, policy_spec_for
from fishrl.config import AgentConfig


class _IgnoreLast(nn.Module):
    """The actor, called with one extra input that it ignores."""

    def __init__(self, net: nn.Module) -> None:
        super().__init__()
        self.net = net

    def forward(self, *inputs: torch.Tensor) -> torch.Tensor:
        return self.net(*inputs[:-1])


def loss_actor(actor: TensorDictModule, critic_key: str) -> TensorDictModule:
    """The actor as TD3Loss must see it: TD3Loss gives the target critic only the next state's
    actor inputs, so a critic reading the privileged `state` needs the actor to list it among its
    inputs (ignored; the same weights)."""
    if critic_key in actor.in_keys:
        return actor
    return TensorDictModule(_IgnoreLast(actor.module), in_keys=[*actor.in_keys, critic_key], out_keys=["action"])


def make_td3_agent(env, cfg: AgentConfig, device: str = "cpu") -> Agent:
    spec = policy_spec_for(env, cfg.actor)
    actor = make_actor(spec).to(device)
    critic = make_critic(env, cfg, device)
    init_lazy(env, device, actor, critic)
    noise = make_noise(env, cfg.exploration, device)
    loss = TD3Loss(
        loss_actor(actor, cfg.critic.input),
        critic,
        bounds=(-spec.v_max, spec.v_max),
        num_qvalue_nets=2,
        policy_noise=cfg.td3.policy_noise,
        noise_clip=cfg.td3.noise_clip,
        loss_function=cfg.loss_function,
    )
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    optimizers = {
        "critic": adam(loss.qvalue_network_params.values(True, True), cfg.lr_critic, cfg.weight_decay),
        "actor": adam(loss.actor_network_params.values(True, True), cfg.lr_actor, cfg.weight_decay),
    }
    explore = TensorDictSequential(actor, noise)
    updater = SoftUpdate(loss, tau=cfg.tau)
    return Agent("td3", actor, critic, explore, noise, loss, updater, optimizers, spec, cfg.td3.policy_delay)
