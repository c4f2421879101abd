"""`fishrl-train`: the one training loop, in the shape of TorchRL's sota-implementations.

The loop owns the run's life: it builds the training env and the learner (`fishrl.learner`: DDPG,
TD3 or SAC in `fishrl.rl`, DAgger in `fishrl.distill`), restores it (`run.checkpoint.Checkpointer`),
writes config.yaml and command.txt, then steps the learner and runs the hooks it says are due:
validation (`eval.validation.validate_policy`) with the kept policies, the metrics row
(`run.tracking`), the checkpoint; at the end, final_metrics.json and the card (`run.card`).
`run.state.TrainState` is the loop's own state; `run.signals`, `run.folder` and `run.job` the
signals, the lock and the Hydra job. The loop, the CLI and the preflight are the only code handed
the whole `TrainConfig`: every other part gets its groups or plain values.

    fishrl-train experiment=debug                    # seconds
    fishrl-train experiment=fast_yaw                 # ~11 min on a 2-core CPU
    fishrl-train experiment=paper                # the paper's settings (~1.5 h)
    fishrl-train experiment=ablations/yaw_hold agent=td3       # another algorithm on the hold preset
    fishrl-train experiment=fast_yaw resume=outputs/train/<run>   # continue a killed run
"""

from __future__ import annotations

import ctypes
import ctypes.util
import dataclasses
import importlib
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

from fishrl.collect import make_train_env
from fishrl.config import TrainConfig, device_name, typed
from fishrl.eval.metrics import targets_met, validation_score
from fishrl.eval.validation import validate_policy
from fishrl.learner import LEARNERS, PLUG_INS, Learner, learner_name
from fishrl.run.card import RunAbout, git_commit, write_card
from fishrl.run.checkpoint import Checkpointer, seed_everything
from fishrl.run.files import to_json
from fishrl.run.folder import RunLock
from fishrl.run.job import hydra_job
from fishrl.run.preflight import check_run, check_train, run_signature
from fishrl.run.signals import JobStopped, StopOnSignal, StopRequested
from fishrl.run.state import TrainState
from fishrl.run.tracking import CurvePlotter, MetricsLog, close_tracker, make_tracker, plain_torchrl_logs

log = logging.getLogger(__name__)


def train(cfg: TrainConfig | DictConfig, run_dir: str | Path) -> dict[str, Any]:
    """Train per `cfg` into `run_dir` (one process per folder) -> the final metrics. The learner
    (`make_learner`): `agent.algorithm` by RL, or DAgger with `distill.teacher`."""
    cfg = cfg if isinstance(cfg, TrainConfig) else typed(cfg, "train")  # every value, before any work
    check_run(cfg)  # and what this machine has (the GPU, the memory), and the teachers it reads
    with RunLock(Path(run_dir)):
        return run_loop(cfg, Path(run_dir))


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


def learners() -> dict[str, type[Learner]]:
    """The registry, filled by importing its plug-in modules (each registers its learner)."""
    for module in PLUG_INS:
        importlib.import_module(module)
    return LEARNERS


def make_learner(cfg: TrainConfig, run_dir: Path) -> Learner:
    """The learner `cfg` asks for (`learner.learner_name`), on the training env (seeded here) and
    handed the fields of the config it reads (its `reads`), not the whole config."""
    cls = learners()[learner_name(cfg.distill)]
    env = make_train_env(**cfg.env_groups())
    env.set_seed(cfg.seed)
    return cls(env, run_dir, **{field: getattr(cfg, field) for field in cls.reads})


def run_about(cfg: TrainConfig) -> RunAbout:
    """What the run is, for its card and its tracker's tags (`cards.RunAbout`)."""
    d = cfg.distill
    return {
        "name": cfg.name,
        "obs": cfg.obs.key,
        "algorithm": "distill" if d.teacher else cfg.agent.algorithm,
        "reward_Q": list(cfg.reward.Q),
        "terminate_on_target": bool(cfg.task.terminate_on_target),
        "seed": int(cfg.seed),
        "torch_threads": int(cfg.torch_threads),
        "teacher": d.teacher,
        "hold_teacher": d.hold_teacher,
    }


def run_loop(cfg: TrainConfig, run_dir: Path) -> dict[str, Any]:
    """The one loop: build the learner, restore, then step it with the validate / log / checkpoint
    hooks it says are due; the run's files, kept policies and card are written here alone."""
    plain_torchrl_logs()
    torch.set_num_threads(cfg.torch_threads)
    keep_freed_memory()
    seed_everything(cfg.seed)
    learner = make_learner(cfg, run_dir)
    checkpointer = Checkpointer(run_dir, learner, cfg.buffer, cfg.resume, run_signature(cfg), cfg.problem())
    state = checkpointer.restore()  # a refused resume raises here, before the run's files are written
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.structured(cfg)))
    (run_dir / "command.txt").write_text(" ".join(sys.argv) + "\n")
    state.start_sitting(git_commit(), learner.rows(), cfg.torch_threads, device_name(learner.device))
    counters, last, timers = state.counters, state.last, state.timers  # updated in place below
    metrics_log = MetricsLog(run_dir, None)
    plot_curve = CurvePlotter(run_dir, cfg.logger.plot_interval_s)
    if checkpointer.resumed or metrics_log.path.exists():
        metrics_log.truncate(counters["frames"])  # a resumed run repeats nothing; a fresh one mixes no runs
    about = run_about(cfg)
    metrics_log.logger = make_tracker(cfg.logger, dataclasses.asdict(cfg), about, run_dir)
    learner.start(state)
    start_frames, latest_reward = counters["frames"], float("nan")
    at = learner.progress(counters)
    bar = tqdm(total=learner.total, initial=at, unit=learner.unit, disable=not cfg.progress_bar)
    t_start = time.perf_counter()

    def wall_s() -> float:
        return state.wall_s + time.perf_counter() - t_start

    done_already = learner.done(counters)  # resuming a finished run: nothing to add
    if done_already:
        log.info("the checkpoint is at %d frames, all this run asks for: nothing to train", counters["frames"])
    with StopOnSignal() as stop:
        for whole in () if done_already else learner.steps(state, stop):
            done = learner.done(counters)
            summary = None
            if whole and learner.validation_due(state, done, cfg.validation.interval_frames):
                t2 = time.perf_counter()
                try:
                    with stop.interruptible():  # a stop ends a validation, however long it swims
                        summary = validate_policy(learner.actor, cfg.validation, cfg.fish, cfg.sim, cfg.obs, cfg.task)
                except StopRequested:  # this step's policy goes unvalidated (a resumed run validates the next)
                    log.warning("validation at %d frames abandoned: stopping", counters["frames"])
                timers["eval"] += time.perf_counter() - t2
            if summary is not None:
                keep_validated(cfg, state, summary, checkpointer, wall_s())
            pending_reward = state.pending.get("train/episode_reward")
            latest_reward = pending_reward[-1] if pending_reward else latest_reward
            fps = (counters["frames"] - start_frames) / max(time.perf_counter() - t_start, 1e-9)
            bar.update(learner.progress(counters) - at)
            at = learner.progress(counters)
            bar.set_postfix(fps=f"{fps:.0f}", ep_reward=f"{latest_reward:.3g}", updates=counters["updates"])
            finished = done or stop.requested
            # a stop keeps its partial row's data in the checkpoint: the resumed run logs on an
            # uninterrupted run's frames
            if whole and learner.log_due(state, done, cfg.logger.interval_frames):
                row = {**log_row(state.pending, counters, timers, fps), "time/wall_s": wall_s()}
                metrics_log.log(row, counters["frames"])
                state.pending, last["log"] = {}, counters["frames"]
                plot_curve()  # at most every logger.plot_interval_s; the end draws it below
            if learner.checkpoint_due(state, cfg.checkpoint.interval_frames) or finished:
                checkpointer.save(state, wall_s())
                last["ckpt"] = counters["frames"]
            if finished:
                break
    bar.close()
    learner.close()
    if metrics_log.rows:  # once, with every row (a run stopped before its first row has none)
        plot_curve(force=True)
    final = {**learner.summary(counters), "wall_s": wall_s(), "stopped_early": stop.requested}
    final["sittings"] = state.end_sitting(final["wall_s"])
    if metrics_log.rows:
        final.update({k: v for k, v in metrics_log.rows[-1].items() if isinstance(v, float)})
    if state.best:
        final["validation_best"] = state.best
    if state.first_met:
        final["time_to_target"] = state.first_met
    (run_dir / "final_metrics.json").write_text(to_json(final, indent=2))
    write_card(run_dir, about, final)
    close_tracker(metrics_log.logger)
    return final


def keep_validated(cfg: TrainConfig, state: TrainState, summary: dict, checkpointer: Checkpointer, wall_s: float):
    """A validation's summary into the next log row, policy_best.pt when it is the best so far,
    the validated policy with `validation.keep_each`, and the first time the targets were met."""
    for k, v in summary.items():
        state.pending.setdefault(f"eval/{k}", []).append(v)
    score = (cfg.validation.score, cfg.validation.line_tolerance_cm)
    if not state.best or validation_score(summary, *score) > validation_score(state.best, *score):
        state.best = {**summary, "frames": float(state.counters["frames"])}
        checkpointer.save_best(state)
    if cfg.validation.keep_each:
        checkpointer.save_validated(state, summary)
    if targets_met(summary):
        state.met_targets(wall_s)
    state.last["val"] = state.counters["frames"]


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
