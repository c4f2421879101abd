"""The `fishrl-*` console scripts run as real processes without paying the imports each time.

An end-to-end test starts a CLI as its user would, and each fresh interpreter spends 5-13 s here
importing torch, TorchRL, Hydra and pandas before the command does anything (~80 such starts in
the suite). `Popen` and `run` below are `subprocess`'s for a `fishrl-*` command: the process is
forked from a server that imported fishrl's command modules once (multiprocessing's forkserver
with a preload), so it is still a separate process with its own pid, working directory,
environment, signals, exit code and output, and the command's own code runs from its entry point
(`fishrl.cli`) on. Anything else, and any run under coverage.py's subprocess measurement
(tools/mutants.py), goes to `subprocess` unchanged.
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
import shutil
import subprocess
import sys
import tempfile
import traceback
import weakref
from pathlib import Path

ENTRY_POINTS = {
    "fishrl-train": "train",
    "fishrl-eval": "evaluate",
    "fishrl-simulate": "simulate",
    "fishrl-figures": "figures",
    "fishrl-report": "report",
}
PRELOAD = ["fishrl.cli", "fishrl.config", "fishrl.train", "fishrl.eval_cli", "fishrl.simulate", "fishrl.figures"]

_context = None


def _server():
    global _context
    if _context is None:
        _context = multiprocessing.get_context("forkserver")
        _context.set_forkserver_preload(PRELOAD)
    return _context


def _forkable(cmd) -> str | None:
    """The `fishrl.cli` function behind `cmd`, when it is a fishrl console script of this venv."""
    if os.environ.get("COVERAGE_PROCESS_START") or os.environ.get("COVERAGE_PROCESS_CONFIG"):
        return None  # coverage.py's `patch = subprocess` measures fresh interpreters only
    script = Path(str(cmd[0]))
    if script.parent != Path(sys.executable).parent:
        return None
    if {"-m", "--multirun"} & set(map(str, cmd)) and not _in_process_sweep(cmd):
        # a sweep that starts its own workers (joblib's loky, Ray, submitit) starts fresh: from a
        # forked parent, a two-job joblib sweep took 335 s, from a fresh one 29 s
        return None
    return ENTRY_POINTS.get(script.name)


def _in_process_sweep(cmd) -> bool:
    """A multirun whose jobs run one after another in its own process (Hydra's basic launcher, the
    default of every fishrl command): no `hydra/launcher=` other than basic, and no `tune=` preset
    (conf/tune/ picks joblib; the only other place a launcher is chosen)."""
    for arg in map(str, cmd[1:]):
        key, _, value = arg.lstrip("+~").partition("=")
        if (key == "hydra/launcher" and value != "basic") or key == "tune":
            return False
    return True


def _child(entry: str, argv: list[str], cwd: str, env: dict, out: str, err: str) -> None:
    """The forked process: the command's directory, environment and output files, then its entry point."""
    from multiprocessing import resource_tracker

    resource_tracker._resource_tracker = resource_tracker.ResourceTracker()  # its own, as a fresh process has
    os.chdir(cwd)
    os.environ.clear()
    os.environ.update(env)
    for fd, path in ((1, out), (2, err)):
        handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(handle, fd)
        os.close(handle)
    sys.stdout = open(1, "w", buffering=1, closefd=False)  # noqa: SIM115 - the process's own stdout
    sys.stderr = open(2, "w", buffering=1, closefd=False)  # noqa: SIM115
    sys.argv = list(argv)
    code = 0
    try:
        import fishrl.cli

        getattr(fishrl.cli, entry)()
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
        if not isinstance(stop.code, int | None):
            print(stop.code, file=sys.stderr)
    except BaseException:  # noqa: BLE001 - reported as an interpreter would, exit status 1
        traceback.print_exc()
        code = 1
    finally:
        atexit._run_exitfuncs()  # what the interpreter runs at exit (a forked child skips it)
        sys.stdout.flush()
        sys.stderr.flush()
    os._exit(code)


class Popen:
    """`subprocess.Popen`'s interface for a forked fishrl command: pid, poll, wait, send_signal,
    kill, terminate, returncode (negative: the signal that ended it), and its output."""

    def __init__(self, cmd, *, entry: str, cwd=None, env=None, text: bool = False) -> None:
        self.args, self.text = list(map(str, cmd)), text
        self._files = tempfile.mkdtemp(prefix="forkcli-")
        weakref.finalize(self, shutil.rmtree, self._files, True)  # the output files go with the handle
        self._out, self._err = os.path.join(self._files, "out"), os.path.join(self._files, "err")
        target = (entry, self.args, str(cwd or os.getcwd()), dict(os.environ if env is None else env))
        self._process = _server().Process(target=_child, args=(*target, self._out, self._err), daemon=False)
        self._process.start()
        self.pid = self._process.pid
        self.returncode: int | None = None

    def poll(self) -> int | None:
        if self.returncode is None and not self._process.is_alive():
            self._process.join()
            self.returncode = self._process.exitcode
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        self._process.join(timeout)
        if self.poll() is None:
            raise subprocess.TimeoutExpired(self.args, timeout)
        assert self.returncode is not None
        return self.returncode

    def send_signal(self, sig: int) -> None:
        if self.poll() is None:
            os.kill(self.pid, sig)

    def kill(self) -> None:
        self.send_signal(9)

    def terminate(self) -> None:
        self.send_signal(15)

    def communicate(self, timeout: float | None = None) -> tuple:
        self.wait(timeout)
        return self.output(self.text)

    def output(self, text: bool) -> tuple:
        out, err = (Path(p).read_bytes() if os.path.exists(p) else b"" for p in (self._out, self._err))
        return (out.decode(errors="replace"), err.decode(errors="replace")) if text else (out, err)


def popen(cmd, cwd=None, stdout=None, stderr=None, env=None, text=False):
    """`subprocess.Popen(cmd, ...)`, forked when `cmd` is a fishrl console script (its output is
    kept in files either way; `communicate` returns it)."""
    entry = _forkable(cmd)
    if entry is None:
        return subprocess.Popen(cmd, cwd=cwd, stdout=stdout, stderr=stderr, env=env, text=text)
    return Popen(cmd, cwd=cwd, env=env, entry=entry, text=text)


def run(cmd, cwd=None, capture_output=False, text=False, timeout=None, env=None, check=False):
    """`subprocess.run(cmd, ...)`, forked when `cmd` is a fishrl console script."""
    entry = _forkable(cmd)
    if entry is None:
        return subprocess.run(
            cmd, cwd=cwd, capture_output=capture_output, text=text, timeout=timeout, env=env, check=check
        )
    proc = Popen(cmd, cwd=cwd, env=env, entry=entry)
    try:
        proc.wait(timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        raise
    out, err = proc.output(text) if capture_output else (None, None)
    shutil.rmtree(proc._files, ignore_errors=True)
    if check and proc.returncode:
        raise subprocess.CalledProcessError(proc.returncode, proc.args, out, err)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)
