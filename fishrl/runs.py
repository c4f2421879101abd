"""Run bookkeeping shared by the CLIs: a status file per job, crash capture, skipping finished jobs.

In a Hydra multirun one failing job must not stop (or corrupt) the rest of the sweep: the wrapper
writes the traceback to `<job>/error.txt` and `status.json` = failed and raises; the launcher records
the job as failed and goes on, and the sweep exits non-zero at its end; Ctrl-C stops the sweep.
A job whose `status.json` says complete, with the same
overrides, is skipped when the sweep is run again (`skip_completed=true`, the default). A folder
that holds a training checkpoint is resumed by a job with the same overrides (`resume=` aside) and
refused to any other (a rerun with other values in the same sweep folder): no command trains over a
checkpoint it did not write.

Long because the job wrapper's policies sit with what they use: status files, the folder lock,
signals, the orphan watchdog, the disk check and the JSON they write; each is small, none is used
without the wrapper.
"""

from __future__ import annotations

import contextlib
import errno
import functools
import json
import logging
import os
import signal
import threading
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from fishrl.errors import CheckpointError, ConfigError, RunFileError
from fishrl.files import atomic_write_text

log = logging.getLogger(__name__)

STATUS = "status.json"


def to_json(obj: Any, **kwargs) -> str:
    """JSON that every reader parses: NaN and infinities (Python's json writes bare `NaN`, which is
    not JSON) become null; anything else that json cannot write becomes its float, or its string."""
    import math

    def clean(x):
        if isinstance(x, dict):
            return {str(k): clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, bool) or x is None or isinstance(x, (int, str)):
            return x
        try:
            x = float(x)
        except (TypeError, ValueError):
            return str(x)
        return x if math.isfinite(x) else None

    return json.dumps(clean(obj), allow_nan=False, **kwargs)


def read_status(job_dir: Path) -> dict:
    """`status.json` as a dict; a missing, torn or crafted one (not a JSON object) reads as no status."""
    try:
        status = json.loads((job_dir / STATUS).read_text())
    except (OSError, ValueError):
        return {}
    return status if isinstance(status, dict) else {}


def write_status(job_dir: Path, status: str, **extra: Any) -> None:
    """`status.json`, atomically; on a full disk it is overwritten in place with the bare status
    (the blocks of the file it replaces are already allocated), so a failure is still recorded."""
    job_dir.mkdir(parents=True, exist_ok=True)
    record = {"status": status, "time": time.strftime("%Y-%m-%d %H:%M:%S"), **extra}
    try:
        atomic_write_text(job_dir / STATUS, to_json(record, indent=2))
    except OSError:
        short = json.dumps({"status": status, "error": str(extra.get("error", ""))[:80]})
        with open(job_dir / STATUS, "r+") as f:
            f.write(short)
            f.truncate()


def existing_folder(path: Path) -> Path | None:
    """The nearest of `path` and its parents that exists (where a write under `path` lands)."""
    path = Path(path)
    return next((p for p in (path, *path.parents) if p.exists()), None)


def free_bytes(path: Path) -> tuple[Path, int]:
    """(the folder that holds `path`, the bytes free on its disk), for a size check before a write."""
    import shutil

    folder = existing_folder(path) or Path("/")  # a relative path's parents end at "."; "/" always exists
    return folder, shutil.disk_usage(folder).free


Preflight = Callable[[DictConfig, Path], None]


def hydra_job(fn: Callable[[DictConfig, Path], Any] | None = None, *, preflight: Preflight | None = None) -> Any:
    """Wrap `fn(cfg, job_dir)` for a `@hydra.main`: status, crash capture, skip finished jobs.
    `preflight(cfg, job_dir)` runs before the job writes anything into its folder (`fishrl.preflight`)."""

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


def refuse_links(job_dir: Path) -> None:
    """Refuse a run folder that holds a symbolic link anywhere inside: every file this tool writes
    there (the lock, configs, metrics, checkpoints, the buffer files the cleanup deletes) would
    land, or be deleted, wherever the link points. Hydra has already opened the job's log file:
    a log that is itself a link is closed first, so not even the refusal is written through it."""
    import os

    links = []
    for root, dirs, files in os.walk(job_dir):  # os.walk does not descend into linked folders
        links += [Path(root) / n for n in dirs + files if (Path(root) / n).is_symlink()]
    if not links:
        return
    root_logger = logging.getLogger()
    for handler in list(root_logger.handlers):
        name = getattr(handler, "baseFilename", None)
        if name and Path(name).is_symlink():
            root_logger.removeHandler(handler)
            handler.close()
    shown = ", ".join(str(p) for p in links[:3]) + (f" and {len(links) - 3} more" if len(links) > 3 else "")
    raise RunFileError(
        f"{job_dir} holds symbolic links ({shown}); this tool writes and deletes files in a run folder, "
        "and would do so wherever they point. Remove the links, or run in another folder (hydra.run.dir=...)."
    )


def save_hydra_files(cfg: DictConfig, hc, job_dir: Path) -> None:
    """`.hydra/config.yaml`, `hydra.yaml` and `overrides.yaml`, as Hydra writes them. The conf files
    set `hydra.output_subdir: null`, so that Hydra does not write them before the job holds the
    folder's lock: a second, refused process would otherwise describe the live run with its own
    overrides (fishrl-report reads them)."""
    from omegaconf import OmegaConf

    out = job_dir / ".hydra"
    out.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(cfg, out / "config.yaml")
    OmegaConf.save(OmegaConf.create({"hydra": hc}), out / "hydra.yaml")
    OmegaConf.save(OmegaConf.create(list(hc.overrides.task)), out / "overrides.yaml")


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


_pending: list[int] = []  # stop signals the job has not acted on yet (see `signals_stop_the_job`)
STOP_SIGNALS = (signal.SIGTERM, signal.SIGHUP, signal.SIGINT, signal.SIGUSR2)
"""What stops a job at its next safe point, checkpointed. SIGUSR2 is SLURM's warning that the job's
--time is near (`--signal=USR2@<hydra.launcher.signal_delay_s>`, submitit's convention)."""


def stop_if_asked() -> None:
    """Raise for a stop signal the job received (`JobStopped`; `KeyboardInterrupt` for SIGINT). The
    handler only notes it: an exception raised from a signal handler lands in whatever runs then,
    and code that turns any exception into its own error (a config's conversion), or C callbacks
    (numba's compiler, through ctypes) that swallow it, lose or corrupt it. Long loops (an
    evaluation's rollout) call this at each step; training's `StopOnSignal` takes a pending one."""
    if _pending:
        signum = _pending[-1]
        _pending.clear()
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise JobStopped(f"signal {signal.Signals(signum).name}")


@contextlib.contextmanager
def signals_stop_the_job():
    """SIGTERM, SIGHUP, SIGINT and SIGUSR2 (`STOP_SIGNALS`) are noted (`stop_if_asked` acts on them
    at the job's next safe point: status "stopped", never a "running" left by a killed process)
    unless the job installs its own handlers (training's `StopOnSignal`, which checkpoints first).
    Off the main thread signals cannot be caught: nothing is changed."""

    def note(signum, frame):
        _pending.append(signum)
        StopOnSignal.last = signal.Signals(signum)
        log.warning("received signal %s: stopping at the next step", signal.Signals(signum).name)

    old = {}
    _pending.clear()
    try:
        for sig in STOP_SIGNALS:
            old[sig] = signal.signal(sig, note)
    except ValueError:  # not the main thread
        pass
    try:
        yield
    finally:
        _pending.clear()
        for sig, handler in old.items():
            signal.signal(sig, handler)


def same_overrides(a: list[str] | None, b: list[str]) -> bool:
    """Whether two command lines describe one run: the same overrides, `resume=` aside (resuming a
    run does not make it another)."""

    def strip(overrides):
        return sorted(o for o in overrides or [] if not o.startswith("resume="))

    return a is not None and strip(a) == strip(b)


def has_training_state(job_dir: Path) -> bool:
    """Whether a training checkpoint (the state file or its previous generation) is in `job_dir`."""
    ckpt = job_dir / "checkpoints"
    return any((ckpt / name).exists() for name in ("training_state.pt", "training_state.prev.pt"))


STOPPED_EXIT = 143  # 128 + SIGTERM: what a shell reports for a process a SIGTERM ended


def leave_for_requeue() -> None:
    """A job of submitit's SLURM launcher that a signal stopped leaves without a result. SLURM's
    requeue (`scontrol requeue`, a preemption) runs it again, it resumes from its checkpoint, and
    the launcher, which waits for each job's result, collects the resumed run's; a cancelled job
    has none, so its sweep fails. Returning would hand the launcher a stopped job as a success,
    and the sweep would end before its job did.

    A job stopped by SLURM's time-limit warning (SIGUSR2) is not requeued by SLURM: submitit's own
    handler, which the job's stop deferred until the checkpoint was written, requeues it
    (`scontrol requeue`, at most `hydra.launcher.max_num_timeout` times) and exits."""
    if os.environ.get("SUBMITIT_EXECUTOR") == "slurm":
        submitit_handler = signal.getsignal(signal.SIGUSR2)
        if StopOnSignal.last == signal.SIGUSR2 and callable(submitit_handler):
            logging.shutdown()
            submitit_handler(signal.SIGUSR2, None)  # requeues, then raises SystemExit
        logging.shutdown()
        os._exit(STOPPED_EXIT)


class JobStopped(BaseException):
    """The job checkpointed and stopped before its end (a signal): status "stopped", so a rerun of
    the sweep resumes it instead of skipping it as complete. A BaseException, as KeyboardInterrupt
    is: code that turns any Exception into its own error (a config's conversion) must let it pass."""


class EndWithParent:
    """In a joblib worker, SIGTERM this process when the process that launched it dies.

    Killing a multirun's parent (even with SIGKILL) would otherwise leave its workers training
    as orphans, racing a rerun for the same folders (the run lock refuses the rerun's jobs). The
    SIGTERM goes through `StopOnSignal`: the job checkpoints and stops, status "stopped". A thread
    polls the parent pid: `PR_SET_PDEATHSIG` follows the thread that forked, which in loky is a
    manager thread, not the process. Once the job has stopped, the worker exits too (its results
    have nowhere to go).
    """

    def __init__(self, enabled: bool, poll_s: float = 1.0) -> None:
        self.enabled, self.poll_s = enabled, poll_s
        self._done: threading.Event | None = None
        self.orphaned = False

    def __enter__(self) -> EndWithParent:
        if self.enabled:
            import os

            parent, done = os.getppid(), threading.Event()
            self._done = done

            def watch() -> None:
                while not done.wait(self.poll_s):
                    if os.getppid() != parent:
                        self.orphaned = True
                        log.warning("the sweep's process %d is gone: stopping this job", parent)
                        os.kill(os.getpid(), signal.SIGTERM)
                        return

            threading.Thread(target=watch, name="end-with-parent", daemon=True).start()
        return self

    def __exit__(self, *exc) -> None:
        if self._done is not None:
            self._done.set()
        if self.orphaned:
            import os

            logging.shutdown()
            os._exit(0)


class StopRequested(Exception):
    """A stop signal arrived inside `StopOnSignal.interruptible()`: what was running is abandoned."""


class StopOnSignal:
    """A stop signal (`STOP_SIGNALS`: a closed terminal or ssh session, SLURM's preemption or time
    limit): finish the current iteration, checkpoint, and exit cleanly, status "stopped". Inside
    `interruptible()` (a validation, which may swim a simulated day) the signal ends the work at
    once instead (`StopRequested`)."""

    last: signal.Signals | None = None  # the last signal any stop received (Ctrl-C ends a whole sweep)

    def __init__(self) -> None:
        self.requested = False
        self._interruptible = False
        self._old: dict[signal.Signals, Any] = {}

    @contextlib.contextmanager
    def interruptible(self):
        if self.requested:
            raise StopRequested("a stop was asked before it began")
        self._interruptible = True
        try:
            yield
        finally:
            self._interruptible = False

    def __enter__(self):
        StopOnSignal.last = None  # this job's signal, not an earlier job's in the same process
        if _pending:  # a signal before the loop began (`signals_stop_the_job` noted it): stop at once
            self.requested, StopOnSignal.last = True, signal.Signals(_pending[-1])
            _pending.clear()
        for sig in STOP_SIGNALS:
            try:
                self._old[sig] = signal.signal(sig, self._handler)
            except ValueError:  # not the main thread
                pass
        return self

    def _handler(self, signum, frame):
        self.requested = True
        StopOnSignal.last = signal.Signals(signum)
        log.warning("received signal %s: checkpointing and stopping after this iteration", signum)
        if self._interruptible:
            self._interruptible = False  # raised once, however many signals follow
            raise StopRequested(f"signal {signum}")

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)


class RunLocked(RuntimeError):
    """Another process is training into this run folder."""


class RunLock:
    """An advisory lock on a run folder (`<run>/.lock`, `fcntl.flock`): a second training process on
    the same folder is refused instead of mixing its checkpoints and metrics with the first one's.
    The operating system drops the lock when its process dies, so a killed run never blocks a resume."""

    _held: set[Path] = set()  # folders this process holds already: the job wrapper, then train()

    def __init__(self, run_dir: Path) -> None:
        self.path = Path(run_dir).resolve() / ".lock"  # the folder resolved, never the lock file
        self._fd: int | None = None

    def __enter__(self) -> RunLock:
        import fcntl
        import os

        if self.path in RunLock._held:
            return self
        try:  # never through a link: the lock file would be written wherever it points
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        except OSError as err:
            if err.errno == errno.ELOOP:
                raise RunFileError(f"{self.path} is a symbolic link ({err.strerror}); remove it.") from None
            raise RunFileError(  # a full disk, a read-only or foreign folder: said before any work
                f"cannot make the run folder's lock {self.path} ({err.strerror}): free some space or fix the "
                "folder's permissions, or run in another folder (hydra.run.dir=...). Nothing was written."
            ) from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 64).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise RunLocked(
                f"{self.path.parent} is in use by another training process (pid {holder}); wait for it, stop it, "
                "or train into another folder (hydra.run.dir=...)."
            ) from None
        try:
            os.ftruncate(fd, 0)
            os.write(fd, str(os.getpid()).encode())
        except OSError as err:
            os.close(fd)
            raise RunFileError(
                f"cannot write the run folder's lock {self.path} ({err.strerror}): free some space, or run in "
                "another folder (hydra.run.dir=...). Nothing was written."
            ) from None
        self._fd = fd
        RunLock._held.add(self.path)
        return self

    def __exit__(self, *exc) -> None:
        import os

        if self._fd is not None:
            RunLock._held.discard(self.path)
            os.close(self._fd)  # closing releases the lock
            self._fd = None
