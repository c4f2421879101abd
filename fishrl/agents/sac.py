"""SAC (Haarnoja et al. 2018) from TorchRL's `SACLoss` (v2: twin critics, no value network) with
the entropy coefficient tuned to a target entropy. The actor is `networks.ActorNet` with a
TanhNormal head on +-V_max: the collector samples it (its own exploration, no added noise), and
evaluation and checkpoints use its deterministic action, v_max * tanh(loc)."""

from __future__ import annotations

from tensordict.nn import TensorDictModule
from torchrl.modules import ProbabilisticActor, TanhNormal
from torchrl.objectives import SACLoss, SoftUpdate, ValueEstimators

from fishrl.agents.base import Agent, adam, init_lazy, make_critic
from fishrl.agents.networks import DistributionParams, actor_in_keys, make_actor, policy_spec_for
from fishrl.config import AgentConfig


def make_sac_agent(env, cfg: AgentConfig, device: str = "cpu") -> Agent:
    spec = policy_spec_for(env, cfg.actor, head="tanh_normal")
    actor = make_actor(spec).to(device)
    params = TensorDictModule(DistributionParams(actor.module), in_keys=actor_in_keys(spec), out_keys=["loc", "scale"])
    sampler = ProbabilisticActor(
        params,
        in_keys=["loc", "scale"],
        spec=env.action_spec.clone().to(device),
        distribution_class=TanhNormal,
        distribution_kwargs={"low": -spec.v_max, "high": spec.v_max},
        return_log_prob=False,
    )
    critic = make_critic(env, cfg, device)
    init_lazy(env, device, actor, sampler, critic)
    sac = cfg.sac
    loss = SACLoss(
        sampler,
        critic,
        num_qvalue_nets=2,
        loss_function=cfg.loss_function,
        alpha_init=sac.alpha_init,
        fixed_alpha=sac.fixed_alpha,
        target_entropy="auto" if sac.target_entropy is None else sac.target_entropy,
        action_spec=env.action_spec,
    )
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    # SACLoss resolves target_entropy="auto" lazily, deleting an attribute and registering a buffer on
    # first use; inside a compiled update that mutation is replayed on every call and breaks state_dict()
    loss.target_entropy  # noqa: B018 - resolve it now, eagerly
    optimizers = {
        "critic": adam(loss.qvalue_network_params.values(True, True), cfg.lr_critic, cfg.weight_decay),
        "actor": adam(loss.actor_network_params.values(True, True), cfg.lr_actor, cfg.weight_decay),
    }
    if not sac.fixed_alpha:
        optimizers["alpha"] = adam([loss.log_alpha], sac.lr_alpha, 0.0)
    updater = SoftUpdate(loss, tau=cfg.tau)
    return Agent("sac", actor, critic, sampler, None, loss, updater, optimizers, spec)
