"""`fishrl-train`: DDPG on the batched fish env, assembled from TorchRL parts.

Reads like the algorithm: logger, seeds, env, agent (actor, critic, OU noise, DDPGLoss, SoftUpdate,
Adam), collector, replay buffer, then the loop: collect -> extend -> update (one gradient step per
env step) -> log -> checkpoint. `train(cfg)` is importable and returns the final metrics.

    fishrl-train experiment=debug                    # seconds
    fishrl-train experiment=fast_yaw                 # ~30 min on a 2-core CPU
    fishrl-train experiment=paper_yaw                # the paper's settings (days)
    fishrl-train experiment=fast_yaw resume=outputs/train/<run>   # continue a killed run
"""

from __future__ import annotations

import json
import logging
import random
import signal
import sys
import time
import types
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import hydra
import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf, open_dict
from tensordict import TensorDict
from torch.optim.adam import adam as adam_update
from torchrl.collectors import Collector
from torchrl.data import LazyMemmapStorage, LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import RandomSampler
from torchrl.envs import Compose, InitTracker, RewardSum, StepCounter, TransformedEnv
from tqdm import tqdm

from fishrl.agents.checkpoint import STATE_FORMAT, CheckpointError, atomic_save, safe_load, save_policy
from fishrl.agents.ddpg import AgentConfig, DDPGAgent, make_ddpg_agent
from fishrl.config import build, to_plain
from fishrl.envs.factory import make_env
from fishrl.errors import ConfigError
from fishrl.reward import TERMS
from fishrl.runs import hydra_job, write_card
from fishrl.schema import validate_train
from fishrl.tracking import LoggerConfig, MetricsLog, make_torchrl_logger, plot_learning_curve

log = logging.getLogger(__name__)

STORAGES = ("memory", "memmap")


@dataclass
class CollectorConfig:
    frames_per_batch: int = 64
    """Env frames per collector iteration (a multiple of env.num_envs)."""
    total_frames: int = 100_000
    init_random_frames: int = 1_000
    """Uniformly random actions before learning starts (and no updates until then)."""
    total_episodes: int | None = None
    """Also stop once this many episodes have ended (the paper: 5000); None: frames only."""

    def __post_init__(self) -> None:
        if self.frames_per_batch < 1 or self.total_frames < 1:
            raise ConfigError("collector.frames_per_batch and collector.total_frames must be >= 1.")

    def check_fits(self, num_envs: int) -> None:
        """A batch must hold whole steps of the batched env."""
        if self.frames_per_batch % num_envs:
            raise ConfigError(
                f"collector.frames_per_batch = {self.frames_per_batch} is not a multiple of env.num_envs = {num_envs}."
            )


@dataclass
class BufferConfig:
    size: int = 1_000_000
    storage: str = "memory"
    """'memory' (LazyTensorStorage) or 'memmap' (LazyMemmapStorage on disk, for image buffers
    larger than RAM: 32.8 KB per pixel transition, so 1,000,000 need ~33 GB)."""
    scratch_dir: str | None = None
    """Where memmap storage lives (default: <run_dir>/buffer)."""
    checkpoint: bool = True
    """Save the buffer's contents with each training checkpoint (memory storage only; memmap
    storage is already on disk). False: a resumed run refills it from scratch."""

    def __post_init__(self) -> None:
        if self.storage not in STORAGES:
            raise ConfigError(f"buffer.storage = {self.storage!r} is unknown; choose one of {STORAGES}.")
        if self.size < 1:
            raise ConfigError(f"buffer.size = {self.size} must be >= 1.")


@dataclass
class CheckpointConfig:
    interval_frames: int = 10_000
    """Write policy.pt and training_state.pt every this many env frames (and at the end)."""


@dataclass
class ValidationConfig:
    """A deterministic yaw grid with the current actor during training: eval/* metrics, and the
    best policy so far (lowest average abs(theta_e), `validation_score`) kept as
    checkpoints/policy_best.pt (DDPG's policy can get worse late in a run; policy.pt stays the
    last one)."""

    interval_frames: int = 0
    """Every this many env frames once updates have begun; 0: never."""
    step_deg: float = 10.0
    offset_deg: float = 5.0
    """Shift of the grid. 5 puts its targets (-175, ..., 175) between the test grid's (-170, ...,
    180; fishrl-eval eval=yaw_grid), so choosing the best policy never looks at the test targets."""
    duration_s: float = 60.0

    def __post_init__(self) -> None:
        if self.interval_frames < 0 or not self.step_deg > 0 or not self.duration_s > 0:
            raise ConfigError(
                "validation.interval_frames must be >= 0 (0: off), validation.step_deg and validation.duration_s > 0."
            )


def validate_policy(agent: DDPGAgent, cfg: DictConfig, val: ValidationConfig) -> dict[str, float]:
    """Run the validation grid with the actor (no exploration noise) -> `yaw_grid_summary`."""
    from fishrl.evaluate import actor_policy, yaw_grid, yaw_grid_summary

    table, _ = yaw_grid(
        actor_policy(agent.actor),
        obs_mode=agent.spec.obs_mode,
        fish=to_plain(cfg.fish),
        sim=to_plain(cfg.sim),
        duration_s=val.duration_s,
        step_deg=val.step_deg,
        threshold_deg=float(cfg.task.get("threshold_deg", 10.0)),
        offset_deg=val.offset_deg,
    )
    return yaw_grid_summary(table)


def validation_score(summary: dict[str, float]) -> float:
    """Higher is better: minus abs(theta_e) averaged over the grid's targets and time.

    One number for reaching and holding. Counting targets settled would not do: a fish that just
    keeps turning crosses every target's band within 60 s, and its mean steady-state error
    averages out near 0; its average abs(theta_e) (~90 deg) gives it away.
    """
    return -summary["mean_abs_error_deg"]


# ---------------------------------------------------------------------------- factories
def make_train_env(cfg: DictConfig) -> TransformedEnv:
    env = make_env(cfg.fish, cfg.sim, cfg.task, cfg.reward, cfg.obs, cfg.env)
    return TransformedEnv(env, Compose(InitTracker(), StepCounter(), RewardSum()))


def make_replay_buffer(cfg: BufferConfig, batch_size: int, run_dir: Path) -> TensorDictReplayBuffer:
    if cfg.storage == "memmap":
        storage = LazyMemmapStorage(cfg.size, scratch_dir=cfg.scratch_dir or str(run_dir / "buffer"), existsok=True)
    else:
        storage = LazyTensorStorage(cfg.size)
    return TensorDictReplayBuffer(storage=storage, sampler=RandomSampler(), batch_size=batch_size)


def make_collector(cfg: CollectorConfig, env, policy, frames_done: int) -> Collector:
    cfg.check_fits(env.batch_size.numel())
    return Collector(
        env,
        policy,
        frames_per_batch=cfg.frames_per_batch,
        total_frames=max(cfg.frames_per_batch, cfg.total_frames - frames_done),
        init_random_frames=max(0, cfg.init_random_frames - frames_done),
    )


def _seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


# ---------------------------------------------------------------------------- state
def _rng_state() -> dict:
    np_state = np.random.get_state()
    return {
        "torch": torch.get_rng_state(),
        "numpy_keys": torch.from_numpy(np_state[1].astype(np.int64)),
        "numpy_pos": int(np_state[2]),
        "python": json.dumps(random.getstate()[1]),
    }


def _set_rng_state(state: dict) -> None:
    torch.set_rng_state(state["torch"])
    np.random.set_state(("MT19937", state["numpy_keys"].numpy().astype(np.uint32), state["numpy_pos"], 0, 0.0))
    random.setstate((3, tuple(json.loads(state["python"])), None))


def model_signature(cfg: DictConfig) -> dict:
    """What a checkpoint must match to be resumed or evaluated: the networks and what they see."""
    return {"obs": to_plain(cfg.obs), "actor": to_plain(cfg.agent.actor), "critic": to_plain(cfg.agent.critic)}


STATE_FILE, PREVIOUS_FILE = "training_state.pt", "training_state.prev.pt"


def load_resume_state(resume: str, run_dir: Path) -> tuple[dict, Path] | None:
    """The training state to resume from: `resume=auto` takes the latest good checkpoint in this run
    directory (none: a fresh start); a path (run directory or file) must hold a good one. Corrupt
    or partial files are reported and skipped, never loaded."""
    auto = str(resume) == "auto"
    base = run_dir if auto else Path(resume)
    if base.is_dir():
        candidates = [base / "checkpoints" / STATE_FILE, base / "checkpoints" / PREVIOUS_FILE]
    else:
        candidates = [base]
    errors = []
    for path in candidates:
        if not path.exists():
            continue
        try:
            return safe_load(path, STATE_FORMAT), path
        except CheckpointError as err:
            log.warning("skipping checkpoint: %s", err)
            errors.append(str(err))
    if auto:
        if errors:
            log.warning("resume=auto: no good checkpoint in %s; starting afresh", run_dir)
        return None
    detail = "; ".join(errors) if errors else f"no {STATE_FILE} at {base}"
    raise CheckpointError(f"cannot resume from {resume!r}: {detail}. Give a run directory or a {STATE_FILE}.")


class _Stop:
    """SIGTERM/SIGINT: finish the current iteration, checkpoint, and exit cleanly."""

    def __init__(self) -> None:
        self.requested = False
        self._old = {}

    def __enter__(self):
        for sig in (signal.SIGTERM, signal.SIGINT):
            try:
                self._old[sig] = signal.signal(sig, self._handler)
            except ValueError:  # not the main thread
                pass
        return self

    def _handler(self, signum, frame):
        self.requested = True
        log.warning("received signal %s: checkpointing and stopping after this iteration", signum)

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)


# ---------------------------------------------------------------------------- update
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


def transition_keys(agent: DDPGAgent) -> list:
    """What the loss reads from a transition; the rest (info, counters) stays out of the buffer."""
    obs = set(agent.actor.in_keys) | set(k for k in agent.critic.in_keys if k != "action")
    keys = list(obs) + ["action"]
    keys += [("next", k) for k in obs] + [("next", k) for k in ("reward", "done", "terminated")]
    return keys


def _batch_stats(data: TensorDict) -> dict[str, float]:
    nxt = data.get("next")
    done = nxt.get("done").squeeze(-1)
    stats = {f"reward/{t}": nxt.get(("info", f"reward_{t}")).mean().item() for t in TERMS}
    stats["train/step_reward"] = nxt.get("reward").mean().item()
    stats["train/physics_faults"] = nxt.get(("info", "physics_fault")).float().sum().item()
    if done.any():
        stats["train/episode_reward"] = nxt.get("episode_reward")[done].mean().item()
        stats["train/episode_length"] = nxt.get("step_count")[done].float().mean().item()
        stats["train/success"] = nxt.get("terminated").squeeze(-1)[done].float().mean().item()
        stats["train/episodes"] = float(done.sum().item())
    return stats


# ---------------------------------------------------------------------------- train
def train(cfg: DictConfig, run_dir: str | Path | None = None) -> dict[str, Any]:
    """Train DDPG per `cfg` (a composed `conf/train.yaml`); returns the final metrics."""
    run_dir = Path(run_dir or cfg.run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    with open_dict(cfg):
        cfg.run_dir = str(run_dir)
    validate_train(cfg)  # every group, before any work
    ckpt_dir = run_dir / "checkpoints"
    torch.set_num_threads(int(cfg.torch_threads))
    agent_cfg = build(AgentConfig, cfg.agent, "agent")
    collector_cfg = build(CollectorConfig, cfg.collector, "collector")
    buffer_cfg = build(BufferConfig, cfg.buffer, "buffer")
    logger_cfg = build(LoggerConfig, cfg.logger, "logger")
    ckpt_cfg = build(CheckpointConfig, cfg.checkpoint, "checkpoint")
    val_cfg = build(ValidationConfig, cfg.get("validation"), "validation")
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    (run_dir / "command.txt").write_text(" ".join(sys.argv) + "\n")

    _seed_everything(int(cfg.seed))
    env = make_train_env(cfg)
    env.set_seed(int(cfg.seed))
    agent = make_ddpg_agent(env, agent_cfg)
    buffer = make_replay_buffer(buffer_cfg, agent_cfg.batch_size, run_dir)
    counters = {"frames": 0, "updates": 0, "episodes": 0, "iteration": 0}
    best: dict[str, float] = {}  # the validation summary of policy_best.pt, and its frames

    metrics_log = MetricsLog(run_dir, None)
    loaded = load_resume_state(str(cfg.resume), run_dir) if cfg.get("resume") else None
    if loaded is None and run_dir.joinpath("metrics.csv").exists():
        metrics_log.truncate(0)  # a fresh start in a used folder: old rows would mix runs
    if loaded is not None:
        state, path = loaded
        if state["signature"] != json.loads(json.dumps(model_signature(cfg))):
            raise CheckpointError(
                f"{path} was trained with another model/obs config:\n  saved: {state['signature']}\n"
                f"  now:   {model_signature(cfg)}\nResume with the same obs and agent settings."
            )
        agent.loss.load_state_dict(state["loss"])
        agent.optim_actor.load_state_dict(state["optim_actor"])
        agent.optim_critic.load_state_dict(state["optim_critic"])
        agent.ou.load_state_dict(state["ou"])
        counters.update(state["counters"])
        best.update(state.get("validation_best", {}))
        _set_rng_state(state["rng"])
        env.base_env.core.generator.set_state(state["env_rng"])
        buffer_dir = path.parent / "buffer"
        if buffer_cfg.storage == "memory" and buffer_dir.exists():
            buffer.loads(buffer_dir)
        metrics_log.truncate(counters["frames"])
        log.info("resumed from %s at %d frames (%d updates)", path, counters["frames"], counters["updates"])

    logger = make_torchrl_logger(logger_cfg, run_dir, cfg.get("name", "fishrl"))
    metrics_log.logger = logger
    if logger is not None and hasattr(logger, "log_hparams"):
        try:
            logger.log_hparams(OmegaConf.to_container(cfg, resolve=True))
        except Exception:  # noqa: BLE001 - hparams are a convenience
            pass

    def meta() -> dict:
        return {"frames": counters["frames"], "task": to_plain(cfg.task), "run_dir": str(run_dir)}

    def save_checkpoint() -> None:
        """Atomic writes; the previous training state is kept as a fallback for resume=auto."""
        latest = ckpt_dir / STATE_FILE
        if latest.exists():
            latest.replace(ckpt_dir / PREVIOUS_FILE)
        save_policy(ckpt_dir / "policy.pt", agent.actor, agent.spec, meta())
        if buffer_cfg.checkpoint and buffer_cfg.storage == "memory" and len(buffer):
            buffer.dumps(ckpt_dir / "buffer")
        atomic_save(
            {
                "format": STATE_FORMAT,
                "signature": json.loads(json.dumps(model_signature(cfg))),
                "loss": agent.loss.state_dict(),
                "optim_actor": agent.optim_actor.state_dict(),
                "optim_critic": agent.optim_critic.state_dict(),
                "ou": agent.ou.state_dict(),
                "counters": dict(counters),
                "validation_best": dict(best),
                "rng": _rng_state(),
                "env_rng": env.base_env.core.generator.get_state(),
            },
            latest,
        )

    collector = make_collector(collector_cfg, env, agent.exploration_policy, counters["frames"])
    keys = transition_keys(agent)
    step_fn = make_update(agent, agent_cfg.reward_scale, agent_cfg.compile)
    total = collector_cfg.total_frames
    start_frames = counters["frames"]
    pending: dict[str, list[float]] = {}
    last_log = counters["frames"]
    last_ckpt = counters["frames"]
    update_debt = 0.0
    t_start = time.perf_counter()
    t_collect = t_update = t_eval = 0.0
    last_val = counters["frames"]
    latest_reward = float("nan")
    bar = tqdm(
        total=total,
        initial=counters["frames"],
        unit="frames",
        dynamic_ncols=True,
        disable=not cfg.get("progress_bar", True),
    )
    t0 = time.perf_counter()
    with _Stop() as stop:
        for data in collector:
            t_collect += time.perf_counter() - t0
            frames = data.numel()
            buffer.extend(data.reshape(-1).select(*keys))
            counters["frames"] += frames
            counters["iteration"] += 1
            stats = _batch_stats(data)
            counters["episodes"] += int(stats.get("train/episodes", 0))
            for k, v in stats.items():
                pending.setdefault(k, []).append(v)
            t1 = time.perf_counter()
            if counters["frames"] >= collector_cfg.init_random_frames and len(buffer) >= agent_cfg.batch_size:
                update_debt += frames * agent_cfg.utd_ratio
                n = int(update_debt)
                update_debt -= n
                if n:
                    # one draw for this iteration's n updates: the buffer does not change between them
                    # and the sampler draws with replacement, so it is n independent batches, cheaper
                    batches = buffer.sample(n * agent_cfg.batch_size).reshape(n, agent_cfg.batch_size)
                    for i in range(n):
                        la, lc = update(step_fn, batches[i])
                        pending.setdefault("loss/actor", []).append(la)
                        pending.setdefault("loss/critic", []).append(lc)
                        counters["updates"] += 1
                agent.ou.step(frames)
            collector.update_policy_weights_()
            t_update += time.perf_counter() - t1
            if (
                val_cfg.interval_frames
                and counters["updates"]
                and counters["frames"] - last_val >= val_cfg.interval_frames
            ):
                t2 = time.perf_counter()
                summary = validate_policy(agent, cfg, val_cfg)
                t_eval += time.perf_counter() - t2
                for k, v in summary.items():
                    pending.setdefault(f"eval/{k}", []).append(v)
                if not best or validation_score(summary) > validation_score(best):
                    best = {**summary, "frames": float(counters["frames"])}
                    save_policy(ckpt_dir / "policy_best.pt", agent.actor, agent.spec, {**meta(), "validation": best})
                last_val = counters["frames"]
            if "train/episode_reward" in stats:
                latest_reward = stats["train/episode_reward"]
            bar.update(frames)
            elapsed = time.perf_counter() - t_start
            bar.set_postfix(
                fps=f"{(counters['frames'] - start_frames) / max(elapsed, 1e-9):.0f}",
                ep_reward=f"{latest_reward:.3g}",
                updates=counters["updates"],
            )
            enough = collector_cfg.total_episodes is not None and counters["episodes"] >= collector_cfg.total_episodes
            finished = counters["frames"] >= total or enough or stop.requested
            if counters["frames"] - last_log >= logger_cfg.interval_frames or finished:
                row = {k: float(np.mean(v)) for k, v in pending.items() if k != "train/episodes"}
                row.update(
                    {
                        "train/episodes_total": counters["episodes"],
                        "train/updates": counters["updates"],
                        "time/collect": t_collect,
                        "time/update": t_update,
                        "time/eval": t_eval,
                        "time/fps": (counters["frames"] - start_frames) / max(elapsed, 1e-9),
                        "time/updates_per_s": counters["updates"] / max(t_update, 1e-9) if t_update else 0.0,
                    }
                )
                metrics_log.log(row, counters["frames"])
                pending = {}
                last_log = counters["frames"]
                plot_learning_curve(metrics_log.path, run_dir / "learning_curve.png")
            if counters["frames"] - last_ckpt >= ckpt_cfg.interval_frames or finished:
                save_checkpoint()
                last_ckpt = counters["frames"]
            if finished:
                break
            t0 = time.perf_counter()
    bar.close()
    collector.shutdown()
    final = {
        "frames": counters["frames"],
        "updates": counters["updates"],
        "episodes": counters["episodes"],
        "wall_s": time.perf_counter() - t_start,
        "stopped_early": stop.requested,
    }
    if metrics_log.rows:
        final.update({k: v for k, v in metrics_log.rows[-1].items() if isinstance(v, float)})
    if best:
        final["validation_best"] = best
    (run_dir / "final_metrics.json").write_text(json.dumps(final, indent=2, default=float))
    write_card(run_dir, cfg, final)
    if logger is not None and hasattr(logger, "experiment") and logger_cfg.backend == "wandb":
        logger.experiment.finish()
    return final


@hydra_job
def _train_job(cfg: DictConfig, job_dir: Path) -> dict:
    final = train(cfg, job_dir)
    log.info("final metrics: %s", json.dumps(final, default=float))
    return final


@hydra.main(version_base="1.3", config_path="conf", config_name="train")
def main(cfg: DictConfig) -> None:
    _train_job(cfg)


if __name__ == "__main__":
    main()
