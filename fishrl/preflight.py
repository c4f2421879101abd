"""Checks made before a run folder is touched: what a command asks of the files it reads (the
checkpoint it resumes) and of the sweep it runs in, as opposed to the config schemas' checks of
the values alone.

One step, called by the Hydra job wrapper before it writes the folder's `.hydra/` files and
`status.json` (a programmatic `train()` refuses the same checkpoints at its restore, before it
writes `config.yaml`): a refused command leaves every file of the run it names as it was (its own
log line aside), so the run's original command still resumes it.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from fishrl.config import EvalConfig, TrainConfig, check_memory, run_problem, typed
from fishrl.errors import CheckpointError, ConfigError


def check_train(cfg: TrainConfig | DictConfig, run_dir: Path) -> None:
    """Refuse a training that cannot give what its command asks: a sweeper that optimises the run's
    return value with validation off (`check_objective`), or a resume that cannot go on
    (`check_resumable`). A value the schema refuses is left to the job, which records it as its
    failure (a sweep's table then shows the job failed, and why)."""
    if not isinstance(cfg, TrainConfig):
        try:
            cfg = typed(cfg, "train")
        except ConfigError:
            return
    check_objective(cfg)
    check_teachers(cfg)
    check_resumable(cfg, Path(run_dir))


EVAL_BYTES_PER_CASE_STEP = 1024
"""What an evaluation holds per case and action step: its rollout's records, the long trajectory
table and its CSV and parquet copies (~860 B measured on a 36-target grid of 6,000 s, rounded up)."""


def check_eval(cfg: EvalConfig | DictConfig, run_dir: Path | None = None) -> None:
    """Refuse an evaluation whose records would not fit in this machine's memory (the suite's cases x
    its action steps, e.g. `eval.step_deg=0.1 eval.duration_s=86400`: 3,600 fish for a day), before
    its folder is written; a value the schema refuses is left to the job, as `check_train` does."""
    if not isinstance(cfg, EvalConfig):
        try:
            cfg = typed(cfg, "evaluate")
        except ConfigError:
            return
    steps = int(cfg.eval.duration_s / cfg.sim.t_a) + 1
    need = cfg.eval.cases() * steps * EVAL_BYTES_PER_CASE_STEP
    check_memory({"the rollout's records (eval.duration_s or the suite's cases)": need}, "fishrl-eval")


def check_teachers(cfg: TrainConfig) -> None:
    """`distill.teacher` and `distill.hold_teacher` must be policy checkpoints (any file passed the
    schema's check that it exists: `distill.teacher=/etc/passwd` failed after the run folder was
    made). ConfigError naming the key; reads the files only when distillation is asked for."""
    paths = {k: getattr(cfg.distill, k) for k in ("teacher", "hold_teacher") if getattr(cfg.distill, k)}
    if not paths:
        return
    from fishrl.agents.checkpoint import POLICY_FORMAT, safe_load

    for key, path in paths.items():
        try:
            safe_load(path, POLICY_FORMAT)
        except CheckpointError as err:
            raise ConfigError(f"distill.{key} = {path!r}: {err}") from None


def check_objective(cfg: TrainConfig) -> None:
    """An Optuna sweep minimises what each job returns, the best validation's score; with validation
    off every trial would train and then return NaN, which Optuna refuses. ConfigError before that."""
    try:
        from hydra.core.hydra_config import HydraConfig

        sweeper = str(HydraConfig.get().sweeper.get("_target_", ""))
    except (ImportError, ValueError):  # not a Hydra job
        return
    if "optuna" in sweeper.lower() and not cfg.validation.interval_frames:
        raise ConfigError(
            "an Optuna sweep minimises each trial's best validation score, and validation.interval_frames = 0 "
            "validates nothing: set validation.interval_frames (e.g. validation.interval_frames=48 "
            "validation.duration_s=10 for a quick try on experiment=debug)."
        )


def check_resumable(cfg: TrainConfig, run_dir: Path) -> None:
    """Refuse `cfg.resume` before the run folder is touched: every checkpoint generation unreadable,
    counters that are not counts, another model (obs, networks, algorithm), or another problem
    (`run_problem`: fish, simulation, reward, obs, task, episodes) than the checkpoint's.
    Distillation states record neither, and are checked for readability and counters only."""
    if not cfg.resume:
        return
    from fishrl.agents.checkpoint import STATE_FORMAT
    from fishrl.distill import DISTILL_FORMAT
    from fishrl.resume import check_counters, check_state, load_resume_state, model_signature

    distilled = cfg.distill.teacher is not None
    loaded = load_resume_state(cfg.resume, run_dir, DISTILL_FORMAT if distilled else STATE_FORMAT)
    if loaded is None:  # resume=auto with no checkpoint yet: a fresh start
        return
    state, path = loaded
    try:
        if distilled:
            check_counters(dict(state["counters"]), path)
        else:
            check_state(state, path, model_signature(cfg), run_problem(cfg))
    except (KeyError, TypeError, ValueError) as err:  # as the restore names a torn state
        raise CheckpointError(f"{path} has the training-state format tag but not its contents ({err!r}).") from None
