"""fishrl.run.folder: a run folder is its own: one process at a time (the lock), no links followed."""

from __future__ import annotations

import os
import signal
import subprocess

import forkcli
import pytest
from conftest import compose_config, debug_train_cmd, wait_for

from fishrl.errors import RunFileError
from fishrl.run.folder import RunLock, refuse_links
from fishrl.train import train


@pytest.mark.slow
def test_a_second_process_on_a_run_folder_is_refused_and_a_killed_ones_lock_dies_with_it(tmp_path):
    from fishrl.run.folder import RunLocked

    run_dir = tmp_path / "run"
    proc = forkcli.popen(
        debug_train_cmd(
            run_dir, "collector.total_frames=100000", obs="pixels", frames=480, log_every=16, checkpoint_every=64
        ),
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )

    def logging() -> bool:
        """the run's first metrics row"""
        return (run_dir / "metrics.csv").exists()

    wait_for(logging, proc=proc)
    status_before = (run_dir / "status.json").read_text()
    with pytest.raises(RunLocked, match=rf"{run_dir} is in use by another training process \(pid {proc.pid}\)"):
        train(compose_config("train", "experiment=debug", "resume=auto"), run_dir)
    assert (run_dir / "status.json").read_text() == status_before  # the refused one touched nothing
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    final = train(compose_config("train", "experiment=debug", "collector.total_frames=480", "resume=auto"), run_dir)
    assert final["frames"] >= 480  # the lock died with the killed process: the resume ran


# ------------------------------------------------------------------ links
@pytest.mark.parametrize("name", [".lock", "config.yaml", "metrics.csv", "checkpoints", "checkpoints/policy.pt"])
def test_a_run_folder_with_a_symlink_inside_is_refused_naming_it_and_nothing_outside_is_touched(tmp_path, name):
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "precious.txt").write_text("keep")
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    link = run / name
    if link.exists():
        link.rmdir()
    link.symlink_to(outside if name == "checkpoints" else outside / "precious.txt")
    with pytest.raises(RunFileError, match=rf"holds symbolic links \({link}\).*Remove the links"):
        refuse_links(run)
    assert (outside / "precious.txt").read_text() == "keep"


def test_the_run_lock_never_opens_a_linked_lock_file(tmp_path):
    (tmp_path / "victim").write_text("keep")
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / ".lock").symlink_to(tmp_path / "victim")
    with pytest.raises(RunFileError, match=r"\.lock is a symbolic link"):
        with RunLock(tmp_path / "run"):
            pass
    assert (tmp_path / "victim").read_text() == "keep"


@pytest.mark.slow
def test_fishrl_train_refuses_a_planted_link_and_writes_nothing_through_it(tmp_path):
    victim = tmp_path / "victim.yaml"
    victim.write_text("keep\n")
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").symlink_to(victim)
    result = forkcli.run(debug_train_cmd(run), cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert result.returncode != 0 and "holds symbolic links" in result.stdout + result.stderr
    assert victim.read_text() == "keep\n"
    assert not (run / "checkpoints").exists() and not (run / "status.json").exists()


def test_a_run_lock_on_a_full_disk_is_a_clear_refusal_not_a_raw_oserror(tmp_path, monkeypatch):
    """On a full disk at the start the lock raised a bare `OSError: [Errno 28]`, and no status."""
    import errno

    real_write = os.write

    def full(fd, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "write", full)
    with pytest.raises(RunFileError, match=r"cannot write the run folder's lock .*\.lock \(No space left on device\)"):
        RunLock(tmp_path / "run").__enter__()
    monkeypatch.setattr(os, "write", real_write)
    with RunLock(tmp_path / "run"):  # the refused one held nothing: the folder can be locked at once
        pass

    def no_inode(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "open", no_inode)
    with pytest.raises(RunFileError, match=r"cannot make the run folder's lock .*free some space"):
        RunLock(tmp_path / "other").__enter__()
