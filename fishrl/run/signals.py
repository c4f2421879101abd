"""How a job stops before its end: a stop signal is noted and acted on at the next safe point
(training checkpoints first), a joblib worker whose sweep died stops too, and a SLURM job leaves
for its requeue."""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import threading
from typing import Any

log = logging.getLogger(__name__)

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
