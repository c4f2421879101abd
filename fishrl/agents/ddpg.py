"""The paper's DDPG agent from TorchRL parts (SPEC "Learning", Algorithm 1): the actor and critic
of `networks`, Ornstein-Uhlenbeck exploration, `DDPGLoss` with a TD(0) target at gamma, the
`SoftUpdate` of both targets and one Adam per network."""

from __future__ import annotations

from tensordict.nn import TensorDictSequential
from torchrl.objectives import DDPGLoss, SoftUpdate, ValueEstimators

from fishrl.agents.base import Agent, adam, init_lazy, make_critic, make_noise
from fishrl.agents.networks import make_actor, policy_spec_for
from fishrl.config import AgentConfig


def make_ddpg_agent(env, cfg: AgentConfig, device: str = "cpu") -> Agent:
    """All on `device` (the env may stay on the CPU: the collector moves its outputs)."""
    spec = policy_spec_for(env, cfg.actor)
    actor = make_actor(spec).to(device)
    critic = make_critic(env, cfg, device)
    init_lazy(env, device, actor, critic)
    noise = make_noise(env, cfg.exploration, device)
    loss = DDPGLoss(actor, critic, loss_function=cfg.loss_function, delay_actor=True, delay_value=True)
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    optimizers = {
        "critic": adam(loss.value_network_params.values(True, True), cfg.lr_critic, cfg.weight_decay),
        "actor": adam(loss.actor_network_params.values(True, True), cfg.lr_actor, cfg.weight_decay),
    }
    explore = TensorDictSequential(actor, noise)
    return Agent("ddpg", actor, critic, explore, noise, loss, SoftUpdate(loss, tau=cfg.tau), optimizers, spec)
