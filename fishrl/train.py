"""`fishrl-train`: DDPG (or TD3, SAC) on the batched fish env, in the shape of TorchRL's sota-implementations.

The loop only: build (env, agent, buffer, collector, update), restore, then for each collected
batch extend the buffer, update, and run the log / validate / checkpoint hooks. The pieces live in
their own modules: `collect` (env, `Collection`), `replay` (the buffer), `update` (the DDPG step),
`train_state` (`TrainState`, each sitting's record), `resume` (`Checkpointer`),
`eval.validation.validate_policy`, `tracking`, `runs` (status, signals, card).

    fishrl-train experiment=debug                    # seconds
    fishrl-train experiment=fast_yaw                 # ~11 min on a 2-core CPU
    fishrl-train experiment=paper                # the paper's settings (~1.5 h)
    fishrl-train experiment=ablations/yaw_hold agent=td3       # another algorithm on the hold preset
    fishrl-train experiment=fast_yaw resume=outputs/train/<run>   # continue a killed run
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import logging
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from fishrl.agents import make_agent
from fishrl.cards import git_commit, write_card
from fishrl.collect import Collection, make_train_env
from fishrl.config import TrainConfig, device_name, resolve_device, typed
from fishrl.eval.metrics import targets_met, validation_score
from fishrl.eval.validation import validate_policy
from fishrl.preflight import check_run, check_train
from fishrl.replay import make_replay_buffer, store
from fishrl.resume import Checkpointer, seed_everything
from fishrl.runs import JobStopped, RunLock, StopOnSignal, StopRequested, hydra_job, to_json
from fishrl.tracking import CurvePlotter, MetricsLog, close_tracker, make_tracker, plain_torchrl_logs
from fishrl.update import lr_annealer, make_update, update

log = logging.getLogger(__name__)


def train(cfg: TrainConfig | DictConfig, run_dir: str | Path) -> dict[str, Any]:
    """Train `cfg.agent.algorithm` per `cfg` into `run_dir` (one process per folder) -> the final metrics."""
    cfg = cfg if isinstance(cfg, TrainConfig) else typed(cfg, "train")  # every value, before any work
    check_run(cfg)  # and what this machine has (the GPU, the memory), and the teachers it reads
    with RunLock(Path(run_dir)):
        if cfg.distill.teacher is not None:  # the fast pixel route: DAgger on a state policy's actions
            from fishrl.distill import distill

            return distill(cfg, Path(run_dir))
        return _train(cfg, Path(run_dir))


def keep_freed_memory() -> bool:
    """Have glibc's malloc keep freed memory for reuse instead of handing it back to the OS.

    Each pixel update allocates and frees ~15 MB tensors (the convolution's output and its
    gradient); by default glibc returns such blocks to the OS, so the next update page-faults them
    in again (~1,200 faults per paper_yaw update, docs/performance.md). The same effect as the
    tcmalloc / jemalloc that PyTorch's CPU tuning guide recommends, without a preload. A no-op
    (False) where the C library is not glibc.
    """
    name = ctypes.util.find_library("c")
    try:
        mallopt = ctypes.CDLL(name).mallopt
    except (OSError, AttributeError, TypeError):
        return False
    m_trim_threshold, m_mmap_threshold = -1, -3
    return bool(mallopt(m_mmap_threshold, 1 << 30) and mallopt(m_trim_threshold, 1 << 30))


def _train(cfg: TrainConfig, run_dir: Path) -> dict[str, Any]:
    """The loop itself: build, restore, then collect -> extend -> update -> validate/log/checkpoint."""
    plain_torchrl_logs()
    torch.set_num_threads(cfg.torch_threads)
    keep_freed_memory()
    seed_everything(cfg.seed)
    env = make_train_env(cfg)
    env.set_seed(cfg.seed)
    device = resolve_device(cfg.device)
    agent = make_agent(env, cfg.agent, device)
    buffer = make_replay_buffer(cfg.buffer, run_dir, device, pixels="pixels" in env.observation_spec.keys())
    collection = Collection(  # its batches where the buffer is
        cfg.collector, env, agent, device, buffer.storage.device, cfg.agent.n_steps, cfg.agent.gamma
    )
    checkpointer = Checkpointer(cfg, run_dir, agent, env, buffer, collection.keys)
    state = checkpointer.restore()  # a refused resume raises here, before the run's files are written
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.structured(cfg)))
    (run_dir / "command.txt").write_text(" ".join(sys.argv) + "\n")
    state.start_sitting(git_commit(), len(buffer), cfg.torch_threads, device_name(device))
    counters, last, timers = state.counters, state.last, state.timers  # updated in place below
    metrics_log = MetricsLog(run_dir, None)
    plot_curve = CurvePlotter(run_dir, cfg.logger.plot_interval_s)
    if checkpointer.resumed or metrics_log.path.exists():
        metrics_log.truncate(counters["frames"])  # a resumed run repeats nothing; a fresh one mixes no runs
    metrics_log.logger = make_tracker(cfg, run_dir)

    collection.start(counters["frames"])
    anneal_lr = lr_annealer(agent, cfg.agent)
    anneal_lr(counters["frames"])
    step_fn = make_update(agent, cfg.agent.reward_scale, cfg.agent.compile, counters["updates"])
    start_frames, latest_reward = counters["frames"], float("nan")
    bar = tqdm(total=cfg.collector.total_frames, initial=start_frames, unit="frames", disable=not cfg.progress_bar)
    t_start = t0 = time.perf_counter()

    def wall_s() -> float:
        return state.wall_s + time.perf_counter() - t_start

    done_already = counters["frames"] >= cfg.collector.total_frames  # resuming a finished run: nothing to add
    if done_already:
        log.info(
            "the checkpoint is at %d of %d frames: nothing to train", counters["frames"], cfg.collector.total_frames
        )
    with StopOnSignal() as stop:
        for data in () if done_already else collection:
            timers["collect"] += time.perf_counter() - t0
            store(buffer, collection.transitions(data))
            counters["frames"] += data.numel()
            counters["iteration"] += 1
            stats = collection.stats(data)
            counters["episodes"] += int(stats.get("train/episodes", 0))
            for k, v in stats.items():
                state.pending.setdefault(k, []).append(v)
            t1 = time.perf_counter()
            if counters["frames"] >= cfg.collector.init_random_frames and len(buffer) >= cfg.agent.batch_size:
                state.update_debt += data.numel() * cfg.agent.utd_ratio
                n = int(state.update_debt)
                state.update_debt -= n
                if n:  # one draw for n updates: the buffer does not change between them (with replacement)
                    batches = buffer.sample(n * cfg.agent.batch_size).reshape(n, cfg.agent.batch_size)
                    for i in range(n):
                        for name, value in update(step_fn, batches[i]).items():
                            state.pending.setdefault(name, []).append(value)
                        counters["updates"] += 1
                if agent.noise is not None:
                    agent.noise.step(data.numel())  # type: ignore[operator]  # TorchRL's annealing step()
                anneal_lr(counters["frames"])
            collection.sync_weights()
            timers["update"] += time.perf_counter() - t1
            enough = cfg.collector.total_episodes is not None and counters["episodes"] >= cfg.collector.total_episodes
            done = counters["frames"] >= cfg.collector.total_frames or enough  # the end, not a stop
            interval = cfg.validation.interval_frames
            due = counters["frames"] - last["val"] >= interval or (done and last["val"] < counters["frames"])
            summary = None
            if interval and counters["updates"] and due:  # the last policy too: policy_best is chosen among all
                t2 = time.perf_counter()
                try:
                    with stop.interruptible():  # a stop ends a validation, however long it swims
                        summary = validate_policy(agent.actor, cfg)
                except StopRequested:
                    log.warning("validation at %d frames abandoned: stopping", counters["frames"])
                timers["eval"] += time.perf_counter() - t2
            if summary is not None:
                for k, v in summary.items():
                    state.pending.setdefault(f"eval/{k}", []).append(v)
                score = (cfg.validation.score, cfg.validation.line_tolerance_cm)
                if not state.best or validation_score(summary, *score) > validation_score(state.best, *score):
                    state.best = {**summary, "frames": float(counters["frames"])}
                    checkpointer.save_best(state)
                if cfg.validation.keep_each:
                    checkpointer.save_validated(state, summary)
                if targets_met(summary):
                    state.met_targets(wall_s())
                last["val"] = counters["frames"]
            latest_reward = stats.get("train/episode_reward", latest_reward)
            elapsed = time.perf_counter() - t_start
            fps = (counters["frames"] - start_frames) / max(elapsed, 1e-9)
            bar.update(data.numel())
            bar.set_postfix(fps=f"{fps:.0f}", ep_reward=f"{latest_reward:.3g}", updates=counters["updates"])
            finished = done or stop.requested
            if counters["frames"] - last["log"] >= cfg.logger.interval_frames or finished:
                metrics_log.log(log_row(state.pending, counters, timers, fps), counters["frames"])
                state.pending, last["log"] = {}, counters["frames"]
                plot_curve(force=finished)
            if counters["frames"] - last["ckpt"] >= cfg.checkpoint.interval_frames or finished:
                checkpointer.save(state, wall_s())
                last["ckpt"] = counters["frames"]
            if finished:
                break
            t0 = time.perf_counter()
    bar.close()
    collection.shutdown()
    final = {**counters, "wall_s": wall_s(), "stopped_early": stop.requested}
    final["sittings"] = state.end_sitting(final["wall_s"])
    final.pop("iteration")
    if metrics_log.rows:
        final.update({k: v for k, v in metrics_log.rows[-1].items() if isinstance(v, float)})
    if state.best:
        final["validation_best"] = state.best
    if state.first_met:
        final["time_to_target"] = state.first_met
    (run_dir / "final_metrics.json").write_text(to_json(final, indent=2))
    write_card(run_dir, cfg, final)
    close_tracker(metrics_log.logger)
    return final


def log_row(pending: dict[str, list[float]], counters: dict, timers: dict, fps: float) -> dict[str, float]:
    """One metrics.csv row: the means of what was gathered since the last row, counters and timings."""
    row = {k: float(np.mean(v)) for k, v in pending.items() if k != "train/episodes"}
    row.update(
        {
            "train/episodes_total": counters["episodes"],
            "train/updates": counters["updates"],
            "time/collect": timers["collect"],
            "time/update": timers["update"],
            "time/eval": timers["eval"],
            "time/fps": fps,
            "time/updates_per_s": counters["updates"] / timers["update"] if timers["update"] else 0.0,
        }
    )
    return row


@hydra_job(preflight=check_train)
def train_job(cfg: DictConfig, job_dir: Path) -> float:
    """One Hydra job; returns what a sweeper minimizes: minus the best validation's score (the yaw
    grid's: its average abs(theta_e) in deg, with `validation.score=hold` its last 30 s' worst),
    or NaN when the run validated nothing (`validation.interval_frames=0`)."""
    log.info("run folder: %s", job_dir.resolve())
    final = train(cfg, job_dir)
    log.info("final metrics: %s", json.dumps(final, default=float))
    log.info("run folder: %s (policy: checkpoints/policy_best.pt, or policy.pt)", job_dir.resolve())
    if final.get("stopped_early"):
        raise JobStopped(f"a signal at {final['frames']} frames, checkpointed")
    best = final.get("validation_best")
    return -validation_score(best, cfg.validation.score, cfg.validation.line_tolerance_cm) if best else float("nan")
