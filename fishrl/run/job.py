"""The Hydra job around every command: a status file per job, crash capture, skipping finished jobs.

In a Hydra multirun one failing job must not stop (or corrupt) the rest of the sweep: the wrapper
writes the traceback to `<job>/error.txt` and `status.json` = failed and raises; the launcher records
the job as failed and goes on, and the sweep exits non-zero at its end; Ctrl-C stops the sweep.
A job whose `status.json` says complete, with the same
overrides, is skipped when the sweep is run again (`skip_completed=true`, the default). A folder
that holds a training checkpoint is resumed by a job with the same overrides (`resume=` aside) and
refused to any other (a rerun with other values in the same sweep folder): no command trains over a
checkpoint it did not write.
"""

from __future__ import annotations

import functools
import logging
import signal
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from fishrl.errors import CheckpointError, ConfigError, RunFileError
from fishrl.run.folder import RunLock, has_training_state, read_status, refuse_links, save_hydra_files, write_status
from fishrl.run.signals import EndWithParent, JobStopped, StopOnSignal, leave_for_requeue, signals_stop_the_job

log = logging.getLogger(__name__)

Preflight = Callable[[DictConfig, Path], None]


def hydra_job(fn: Callable[[DictConfig, Path], Any] | None = None, *, preflight: Preflight | None = None) -> Any:
    """Wrap `fn(cfg, job_dir)` for a `@hydra.main`: status, crash capture, skip finished jobs.
    `preflight(cfg, job_dir)` runs before the job writes anything into its folder (`fishrl.run.preflight`)."""

    def decorate(fn: Callable[[DictConfig, Path], Any]) -> Callable[[DictConfig], Any]:
        @functools.wraps(fn)
        def wrapper(cfg: DictConfig) -> Any:
            from hydra.core.hydra_config import HydraConfig
            from hydra.types import RunMode

            hc = HydraConfig.get()
            job_dir = Path(hc.runtime.output_dir)
            multirun = hc.mode == RunMode.MULTIRUN
            in_worker = multirun and "joblib" in str(hc.launcher.get("_target_", ""))
            refuse_links(job_dir)
            with RunLock(job_dir), EndWithParent(enabled=in_worker):
                return _run_job(fn, cfg, job_dir, hc, multirun, preflight, hydra_files=True)

        return wrapper

    return decorate(fn) if fn is not None else decorate


def _run_job(
    fn, cfg: DictConfig, job_dir: Path, hc, multirun: bool, preflight: Preflight | None = None, hydra_files=False
) -> Any:
    """The job, with its status and crash capture (the wrapper holds the folder's lock). What to do
    with the folder (skip, refuse, resume) and the preflight are decided before anything in it is
    written; then `.hydra/` (with `hydra_files`) and status.json."""
    overrides = list(hc.overrides.task)
    done = read_status(job_dir)
    checkpointed = "resume" in cfg and has_training_state(job_dir)  # a training folder, not an evaluation's
    if multirun and cfg.get("skip_completed", True) and done.get("status") == "complete":
        if same_overrides(done.get("overrides"), overrides):
            log.info("skipping %s: already complete with the same overrides", job_dir)
            return done.get("result")
        if not checkpointed:  # a training checkpoint is refused below, never run over
            log.warning(
                "%s was complete with other overrides %s; running %s in it afresh",
                job_dir,
                done.get("overrides"),
                overrides,
            )
    same_job = not done or same_overrides(done.get("overrides"), overrides)
    refusal: Exception | None = None
    if checkpointed and cfg.resume is None and not same_job:  # never start over on another run's checkpoint
        refusal = RunFileError(
            f"{job_dir} holds the checkpoint of another run (overrides {done.get('overrides')}, not {overrides}). "
            "Continue that run with resume=auto, or train into another folder (hydra.run.dir=...)."
        )
    elif checkpointed and cfg.resume is None:
        if not multirun and done.get("status") == "complete" and cfg.get("skip_completed", True):
            log.info(
                "%s is complete with the same overrides: nothing to train (start again in another folder)", job_dir
            )
            return done.get("result")
        from omegaconf import open_dict

        log.warning("%s holds this run's checkpoint: resuming it (as resume=auto)", job_dir)
        with open_dict(cfg):  # the same command again goes on from its checkpoint, never over it
            cfg.resume = "auto"
    if refusal is None and preflight is not None:
        try:
            preflight(cfg, job_dir)
        except (CheckpointError, ConfigError, RunFileError) as err:
            refusal = err
    if refusal is not None:  # in a multirun the launcher records the job failed and goes on, and the
        if multirun:  # sweep exits non-zero at its end (Hydra raises the first failure then)
            log.error("job not run, its folder left as it was: %s", refusal)
        raise refusal
    if hydra_files:
        save_hydra_files(cfg, hc, job_dir)  # only once the folder is this process's and the job will run
    try:
        with signals_stop_the_job():  # first: a signal that finds the job "running" is caught
            write_status(job_dir, "running", overrides=overrides)
            result = fn(cfg, job_dir)
    except JobStopped as stopped:
        write_status(job_dir, "stopped", overrides=overrides, reason=str(stopped))
        log.warning("job %s stopped before its end (%s); run it again to resume", job_dir, stopped)
        if multirun and StopOnSignal.last == signal.SIGINT:  # Ctrl-C stops the sweep, not this job alone
            raise KeyboardInterrupt from None
        leave_for_requeue()
        return None
    except KeyboardInterrupt:  # Ctrl-C: stopped by its user, not failed (a rerun runs it again)
        write_status(job_dir, "stopped", overrides=overrides, reason="interrupted (Ctrl-C)")
        log.warning("job %s interrupted (Ctrl-C); run it again to resume", job_dir)
        raise
    except BaseException as err:  # noqa: BLE001 - recorded, then re-raised or contained
        try:
            (job_dir / "error.txt").write_text(traceback.format_exc())
        except OSError as disk:  # a full disk: the log and status.json below still say what happened
            log.error("could not write %s (%s)", job_dir / "error.txt", disk)
        write_status(job_dir, "failed", error=f"{type(err).__name__}: {err}", overrides=overrides)
        log.error("job %s failed: %s: %s (traceback in %s)", job_dir, type(err).__name__, err, job_dir / "error.txt")
        raise  # a multirun's launcher records it and goes on; the sweep then exits non-zero
    write_status(
        job_dir,
        "complete",
        overrides=overrides,
        result=result if isinstance(result, (int, float, str, dict)) else None,
    )
    (job_dir / "error.txt").unlink(missing_ok=True)  # an earlier attempt's, which this one outlived
    return result


def same_overrides(a: list[str] | None, b: list[str]) -> bool:
    """Whether two command lines describe one run: the same overrides, `resume=` aside (resuming a
    run does not make it another)."""

    def strip(overrides):
        return sorted(o for o in overrides or [] if not o.startswith("resume="))

    return a is not None and strip(a) == strip(b)
