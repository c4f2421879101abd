"""Checks made before a run folder is touched: what a command asks of the files it reads (the
checkpoint it resumes), as opposed to the config schemas' checks of the values alone.

One step, called by the Hydra job wrapper before it writes the folder's `.hydra/` files and
`status.json`, and by `train()` before `config.yaml`: a refused command leaves every file of the
run it names as it was (its own log line aside), so the run's original command still resumes it.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from fishrl.config import TrainConfig, typed


def check_train(cfg: TrainConfig | DictConfig, run_dir: Path) -> None:
    """Refuse a training whose resume cannot go on: every checkpoint generation unreadable, another
    model (obs, networks, algorithm), or another problem (fish, simulation, reward, obs, task,
    episodes) than the one the checkpoint was trained on. Raises `CheckpointError`."""
    cfg = cfg if isinstance(cfg, TrainConfig) else typed(cfg, "train")
    if not cfg.resume:
        return
    from fishrl.agents.checkpoint import STATE_FORMAT, CheckpointError
    from fishrl.resume import check_counters, load_resume_state, model_signature, problem_changes, run_problem

    distilled = cfg.distill.teacher is not None
    if distilled:
        from fishrl.distill import DISTILL_FORMAT
    fmt = DISTILL_FORMAT if distilled else STATE_FORMAT
    loaded = load_resume_state(cfg.resume, Path(run_dir), fmt)
    if loaded is None:  # resume=auto with no checkpoint yet: a fresh start
        return
    state, path = loaded
    try:
        check_counters(dict(state["counters"]), path)
    except (KeyError, TypeError, ValueError) as err:
        raise CheckpointError(f"{path} has the training-state format tag but no counters ({err!r}).") from None
    if not distilled and state.get("signature") != model_signature(cfg):
        raise CheckpointError(
            f"{path} was trained with another model/obs config:\n  saved: {state.get('signature')}\n"
            f"  now:   {model_signature(cfg)}\nResume with the same obs and agent settings, or train into "
            "another folder (hydra.run.dir=...). Nothing was changed."
        )
    saved = state.get("problem")
    if isinstance(saved, dict) and saved:  # checkpoints written before the record was kept have none
        changes = problem_changes(saved, run_problem(cfg))
        if changes:
            shown = "; ".join(changes[:6]) + (f"; and {len(changes) - 6} more" if len(changes) > 6 else "")
            raise CheckpointError(
                f"{path} was trained on another problem than this command describes ({shown}). A resume "
                "goes on with the checkpoint's fish, simulation, reward, observation, task and episodes: "
                "drop those overrides, or train into another folder (hydra.run.dir=...). Nothing was changed."
            )
