"""The DDPG update: TorchRL's `DDPGLoss`, one gradient, two Adam steps and the `SoftUpdate`,
optionally as one compiled graph (`make_update`), and the guard that refuses non-finite losses
(`update`). `tests/test_train.py` holds it to the textbook eager step."""

from __future__ import annotations

import types

import numpy as np
import torch
from tensordict import TensorDict
from torch.optim.adam import adam as adam_update

from fishrl.agents.ddpg import DDPGAgent


def _adam_state(optim: torch.optim.Adam) -> None:
    """Create Adam's per-parameter state now (torch creates it lazily in the first step())."""
    for group in optim.param_groups:
        fresh = [p for p in group["params"] if len(optim.state[p]) == 0]
        for p in fresh:
            p.grad = torch.zeros_like(p)
        optim._init_group(group, [], [], [], [], [], [])
        for p in fresh:
            p.grad = None


def _adam_apply(optim: torch.optim.Adam, grads: list[torch.Tensor]) -> None:
    """`Adam.step()` with the gradients passed in rather than read from `.grad`.

    The same update (`torch.optim.adam.adam`, imported as `adam_update`, on the optimizer's own
    state and group settings); assigning `.grad` inside a compiled graph would break it in two.
    """
    i = 0
    for group in optim.param_groups:
        params = group["params"]
        state = [optim.state[p] for p in params]
        beta1, beta2 = group["betas"]
        adam_update(
            params,
            grads[i : i + len(params)],
            [s["exp_avg"] for s in state],
            [s["exp_avg_sq"] for s in state],
            [s["max_exp_avg_sq"] for s in state] if group["amsgrad"] else [],
            [s["step"] for s in state],
            foreach=group["foreach"],
            capturable=group["capturable"],
            differentiable=group["differentiable"],
            fused=group["fused"],
            decoupled_weight_decay=group["decoupled_weight_decay"],
            amsgrad=group["amsgrad"],
            beta1=beta1,
            beta2=beta2,
            lr=group["lr"],
            weight_decay=group["weight_decay"],
            eps=group["eps"],
            maximize=group["maximize"],
        )
        i += len(params)


def make_update(agent: DDPGAgent, reward_scale: float, compile: bool = False):
    """One whole DDPG update on a sampled batch -> tensor([loss_actor, loss_critic]).

    TorchRL's `DDPGLoss`, one gradient of (actor loss + critic loss) (the actor loss reads the
    critic through detached parameters, so one gradient serves both), the two Adam steps and the
    `SoftUpdate` of the targets. With `compile`, all of it is one `torch.compile`d graph
    (`fullgraph=True`; ~5x the updates/s of eager for 64 x 64 nets on CPU, ~30 s to compile;
    benchmarks/update.py, docs/performance.md):
    - the gradient is `torch.autograd.grad`, traced into the graph (`trace_autograd_ops`), where a
      `.backward()` would break it, and Adam takes it as an argument (`_adam_apply`);
    - each call checks tensor guards only (`keep_tensor_guards_unsafe`): with 64 x 64 networks the
      default guards on the TensorDict, module and optimizer objects cost as much as the
      arithmetic. Only tensors change between the calls of one run, and each `make_update`
      compiles a private copy of the code (dynamo caches graphs per code object; one graph, so no
      other frame is compiled), so a second run in the same process (a multirun over lr or
      reward scale) never reuses the first one's graphs.
    """
    optims = (agent.optim_critic, agent.optim_actor)
    for optim in optims:
        _adam_state(optim)
    params = [p for optim in optims for group in optim.param_groups for p in group["params"]]
    n_critic = sum(len(g["params"]) for g in agent.optim_critic.param_groups)

    def step(batch: TensorDict) -> torch.Tensor:
        if reward_scale != 1.0:
            batch = batch.clone(False)
            batch.set(("next", "reward"), batch.get(("next", "reward")) * reward_scale)
        loss_td = agent.loss(batch)
        loss_actor, loss_critic = loss_td["loss_actor"], loss_td["loss_value"]
        losses = torch.stack([loss_actor.detach(), loss_critic.detach()])
        total = loss_actor + loss_critic
        del loss_td, loss_actor, loss_critic  # nothing that outlives the gradient may hold its graph
        grads = torch.autograd.grad(total, params)
        with torch.no_grad():
            _adam_apply(agent.optim_critic, grads[:n_critic])
            _adam_apply(agent.optim_actor, grads[n_critic:])
        agent.target_updater.step()
        return losses

    if not compile:
        return step
    private = types.FunctionType(step.__code__.replace(), step.__globals__, "ddpg_update", None, step.__closure__)
    compiled = torch.compile(
        private, fullgraph=True, options={"guard_filter_fn": torch.compiler.keep_tensor_guards_unsafe}
    )

    def compiled_step(batch: TensorDict) -> torch.Tensor:
        with torch._dynamo.config.patch(trace_autograd_ops=True):
            return compiled(batch)

    return compiled_step


def update(step_fn, batch: TensorDict) -> tuple[float, float]:
    """One update (`make_update`), refusing non-finite losses -> (loss_actor, loss_critic)."""
    loss_actor, loss_critic = step_fn(batch).tolist()
    for name, value in (("critic", loss_critic), ("actor", loss_actor)):
        if not np.isfinite(value):
            rew = batch.get(("next", "reward"))
            raise FloatingPointError(
                f"loss/{name} is {value} (non-finite) at this update. Batch rewards: min "
                f"{rew.min().item():.3g}, max {rew.max().item():.3g}, all finite: {bool(torch.isfinite(rew).all())}; "
                f"observations all finite: {bool(torch.isfinite(batch.get('observation')).all())}. "
                "Lower agent.lr_critic or agent.reward_scale, or check the fish parameters."
            )
    return loss_actor, loss_critic
