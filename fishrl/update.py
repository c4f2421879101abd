"""The update: TorchRL's loss (DDPG, TD3, SAC), one gradient, Adam steps and the `SoftUpdate`,
optionally as one compiled graph (`make_update`), and the guard that refuses non-finite losses
(`update`). `tests/test_train.py` holds it to the textbook eager step."""

from __future__ import annotations

import types
import warnings
from collections.abc import Callable

import numpy as np
import torch
from tensordict import TensorDict
from torch.optim.adam import adam as adam_update

from fishrl.agents.base import Agent
from fishrl.config import AgentConfig


def _as_adam(optim: torch.optim.Optimizer) -> torch.optim.Adam:
    """The update applies Adam's own step function to Adam's state: any other optimizer is refused."""
    if not isinstance(optim, torch.optim.Adam):
        raise TypeError(f"make_update steps Adam optimizers; got {type(optim).__name__}")
    return optim


def _capturable_on_gpus(optim: torch.optim.Adam) -> None:
    """Adam groups whose parameters are all on a GPU become `capturable`, their step counts on the
    GPU; the others are not (torch's default).

    Compiling the update, dynamo reads every group as `capturable=True` (torch's
    `OptimizerVariable._set_capturable`), and torch's capturable Adam wants the counts on the
    parameters' device; it is also the only foreach Adam that takes the annealed tensor lr
    (`lr_annealer`) without a host sync per parameter. A checkpoint restores its groups' flag, so
    it is set again here both ways: a CPU run resumed on a GPU and a GPU run resumed on the CPU
    (where eager capturable Adam is refused) each step as their device wants.
    """
    for group in optim.param_groups:
        on_gpu = bool(group["params"]) and all(p.is_cuda for p in group["params"])
        group["capturable"] = on_gpu
        if on_gpu:
            for p in group["params"]:
                state = optim.state[p]
                if "step" in state:
                    state["step"] = state["step"].to(p.device, torch.float32)


def _adam_state(optim: torch.optim.Adam) -> None:
    """Create Adam's per-parameter state now (torch creates it lazily in the first step()), as
    capturable where the parameters are on a GPU (`_capturable_on_gpus`)."""
    _capturable_on_gpus(optim)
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


# TorchRL's loss keys -> our metric names (DDPGLoss calls the critic's loss_value, TD3/SACLoss loss_qvalue)
LOSS_NAMES = {
    "loss_actor": "loss/actor",
    "loss_value": "loss/critic",
    "loss_qvalue": "loss/critic",
    "loss_alpha": "loss/alpha",
}


# tensordict 0.14 warns while dynamo traces our update (a deprecated dynamo flag it still reads,
# and lock_() in a graph, which our losses do not rely on): noise on every compiled run, not ours.
warnings.filterwarnings("ignore", message=r"torch\._dynamo\.config\.inline_inbuilt_nn_modules is deprecated")
warnings.filterwarnings("ignore", message=r"Using lock_\(\) inside a compiled graph")


def _compiled(step, name: str):
    """`step` as one `torch.compile`d graph with tensor guards only, on a private copy of its code."""
    private = types.FunctionType(step.__code__.replace(), step.__globals__, name, None, step.__closure__)
    compiled = torch.compile(
        private, fullgraph=True, options={"guard_filter_fn": torch.compiler.keep_tensor_guards_unsafe}
    )

    def compiled_step(batch: TensorDict) -> dict[str, torch.Tensor]:
        with torch._dynamo.config.patch(trace_autograd_ops=True):
            return compiled(batch)

    return compiled_step


def make_update(agent: Agent, reward_scale: float, compile: bool = False, updates_done: int = 0):
    """One whole update on a sampled batch -> {metric name: tensor} (loss/actor, loss/critic, and
    for SAC loss/alpha and sac/alpha).

    TorchRL's loss (DDPGLoss, TD3Loss or SACLoss), one gradient of the sum of its losses (each loss
    reads the other networks through detached parameters, so one gradient serves all), one Adam step
    per optimizer and the `SoftUpdate` of the targets. TD3 updates the actor and the targets only
    every `agent.policy_delay` updates (the others: the critic loss and its step alone), counted
    from `updates_done` so a resumed run keeps the phase. With `compile`, each step is one
    `torch.compile`d graph (`fullgraph=True`; ~5x the updates/s of eager for 64 x 64 nets on CPU,
    ~30 s to compile; benchmarks/update.py, docs/performance.md):
    - the gradient is `torch.autograd.grad`, traced into the graph (`trace_autograd_ops`), where a
      `.backward()` would break it, and Adam takes it as an argument (`_adam_apply`);
    - each call checks tensor guards only (`keep_tensor_guards_unsafe`): with 64 x 64 networks the
      default guards on the TensorDict, module and optimizer objects cost as much as the
      arithmetic. Only tensors change between the calls of one run, and each `make_update`
      compiles a private copy of the code (dynamo caches graphs per code object; one graph, so no
      other frame is compiled), so a second run in the same process (a multirun over lr or
      reward scale) never reuses the first one's graphs.
    """
    adams = {name: _as_adam(optim) for name, optim in agent.optimizers.items()}
    for optim in adams.values():
        _adam_state(optim)

    def params_of(*names: str) -> list[torch.Tensor]:
        return [p for n in names for group in adams[n].param_groups for p in group["params"]]

    def scaled(batch: TensorDict) -> TensorDict:
        if reward_scale != 1.0:
            batch = batch.clone(False)
            batch.set(("next", "reward"), batch.get(("next", "reward")) * reward_scale)
        return batch

    def apply(names, grads) -> None:
        i = 0
        with torch.no_grad():
            for name in names:
                n = sum(len(g["params"]) for g in adams[name].param_groups)
                _adam_apply(adams[name], grads[i : i + n])
                i += n

    names = list(agent.optimizers)
    params = params_of(*names)

    def step(batch: TensorDict) -> dict[str, torch.Tensor]:
        loss_td = agent.loss(scaled(batch))
        out, total = {}, None
        for key in LOSS_NAMES:  # loops, not comprehensions: those would close over loss_td (no `del`)
            if key in loss_td.keys():
                out[LOSS_NAMES[key]] = loss_td[key].detach()
                total = loss_td[key] if total is None else total + loss_td[key]
        if "alpha" in loss_td.keys():
            out["sac/alpha"] = loss_td["alpha"].detach()
        del loss_td  # nothing that outlives the gradient may hold its graph
        assert total is not None, "the loss module gave no loss"
        apply(names, torch.autograd.grad(total, params))
        agent.target_updater.step()
        return out

    if agent.policy_delay == 1:
        return _compiled(step, f"{agent.algorithm}_update") if compile else step

    critic_params = params_of("critic")

    def critic_step(batch: TensorDict) -> dict[str, torch.Tensor]:
        loss_critic, _ = agent.loss.value_loss(scaled(batch))
        out = {"loss/critic": loss_critic.detach()}
        apply(["critic"], torch.autograd.grad(loss_critic, critic_params))
        return out

    full, critic_only = (
        (_compiled(step, f"{agent.algorithm}_update"), _compiled(critic_step, f"{agent.algorithm}_critic_update"))
        if compile
        else (step, critic_step)
    )
    count = [updates_done]

    def delayed_step(batch: TensorDict) -> dict[str, torch.Tensor]:
        out = (full if count[0] % agent.policy_delay == 0 else critic_only)(batch)
        count[0] += 1
        return out

    return delayed_step


def lr_annealer(agent: Agent, cfg: AgentConfig) -> Callable[[int], None]:
    """`anneal(frames)`: set the actor's and critic's learning rates for `frames` collected, falling
    linearly from lr_actor and lr_critic to `lr_end` times them over `lr_annealing_frames`
    (SAC's alpha keeps its own). With lr_end = 1 (the default) nothing changes: a no-op.

    Our own rather than a `torch.optim.lr_scheduler`: those count `optimizer.step()` calls, which
    the update (Adam applied inside one graph) never makes. The rates become 0-dim tensors that
    are filled in place, so the compiled update, which guards on tensors only, reads each new value
    instead of the float it was traced with. `initial_lr` keeps the configured rate (what a resume
    compares, `rl.apply_settings`).
    """
    base = {"actor": cfg.lr_actor, "critic": cfg.lr_critic}
    groups = [(g, base[name]) for name, optim in agent.optimizers.items() if name in base for g in optim.param_groups]
    if cfg.lr_end == 1.0:
        for group, lr in groups:  # resumed from an annealed run: back to the constant rate
            if group.pop("initial_lr", None) is not None:
                group["lr"] = lr
        return lambda frames: None
    for group, lr in groups:
        group["initial_lr"] = lr
        if not isinstance(group["lr"], torch.Tensor):
            group["lr"] = torch.tensor(float(group["lr"]), device=group["params"][0].device)

    def anneal(frames: int) -> None:
        share = 1.0 - (1.0 - cfg.lr_end) * min(1.0, frames / cfg.lr_annealing_frames)
        for group, lr in groups:
            group["lr"].fill_(lr * share)

    return anneal


def update(step_fn, batch: TensorDict) -> dict[str, float]:
    """One update (`make_update`), refusing non-finite losses -> {metric name: value}."""
    losses = step_fn(batch)
    out = dict(zip(losses, torch.stack(list(losses.values())).tolist()))  # one host sync, not one a loss
    for name, value in out.items():
        if not np.isfinite(value):
            rew = batch.get(("next", "reward"))
            raise FloatingPointError(
                f"{name} is {value} (non-finite) at this update. Batch rewards: min "
                f"{rew.min().item():.3g}, max {rew.max().item():.3g}, all finite: {bool(torch.isfinite(rew).all())}; "
                f"observations all finite: {bool(torch.isfinite(batch.get('observation')).all())}. "
                "Lower agent.lr_critic or agent.reward_scale, or check the fish parameters."
            )
    return out
