"""A run folder: its `status.json`, the lock one training process holds on it, the symbolic links
it refuses, the Hydra files written once the folder is the job's, and whether it holds a checkpoint."""

from __future__ import annotations

import errno
import json
import logging
import os
import time
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from fishrl.errors import RunFileError
from fishrl.run.files import atomic_write_text, to_json

STATUS = "status.json"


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


def refuse_links(job_dir: Path) -> None:
    """Refuse a run folder that holds a symbolic link anywhere inside: every file this tool writes
    there (the lock, configs, metrics, checkpoints, the buffer files the cleanup deletes) would
    land, or be deleted, wherever the link points. Hydra has already opened the job's log file:
    a log that is itself a link is closed first, so not even the refusal is written through it."""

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


def has_training_state(job_dir: Path) -> bool:
    """Whether a training checkpoint (the state file or its previous generation) is in `job_dir`."""
    ckpt = job_dir / "checkpoints"
    return any((ckpt / name).exists() for name in ("training_state.pt", "training_state.prev.pt"))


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
        if self._fd is not None:
            RunLock._held.discard(self.path)
            os.close(self._fd)  # closing releases the lock
            self._fd = None
