"""fishrl.run.checkpoint: a killed, torn or full-disk checkpoint resumes one whole generation, or is
refused naming the file; a resume repeats and loses nothing."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import forkcli
import pandas as pd
import pytest
import torch
from conftest import checkpoint_frames, compose_config, debug_train_cmd

from fishrl.agents import CheckpointError
from fishrl.config import typed
from fishrl.train import train


@pytest.mark.slow
@pytest.mark.parametrize("checkpoint_every", [64, 40])  # 40: checkpoints between two logged rows
def test_sigkill_mid_run_then_resume_auto_loses_and_repeats_nothing(tmp_path, checkpoint_every):
    run_dir = tmp_path / "run"
    cmd = debug_train_cmd(run_dir, obs="pixels", frames=480, log_every=16, checkpoint_every=checkpoint_every)
    proc = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    unaligned = checkpoint_every % 16 != 0  # then kill after a checkpoint that falls between two rows

    def ready(frames: int) -> bool:
        return frames >= 128 and (not unaligned or frames % 16 != 0)

    deadline = time.time() + 900
    while time.time() < deadline and proc.poll() is None:
        if ready(checkpoint_frames(run_dir)):  # frozen, then seen again: no checkpoint lands in between
            os.kill(proc.pid, signal.SIGSTOP)
            if ready(checkpoint_frames(run_dir)):
                break
            os.kill(proc.pid, signal.SIGCONT)
        time.sleep(0.05)
    assert proc.poll() is None, "the run finished before it could be killed; make it longer"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = checkpoint_frames(run_dir)
    assert ready(killed_at) and killed_at < 480, killed_at
    result = forkcli.run([*cmd, "resume=auto"], cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, result.stderr[-2000:]
    assert (
        f"resumed from {run_dir / 'checkpoints' / 'training_state.pt'} at {killed_at} frames"
        in result.stdout + result.stderr
    )
    metrics = pd.read_csv(run_dir / "metrics.csv")
    assert metrics.frames.tolist() == list(range(16, 481, 16))  # every interval exactly once
    assert checkpoint_frames(run_dir) == 480
    assert metrics["train/updates"].iloc[-1] == 472  # as a straight run: one per frame after the first 8


@pytest.mark.slow
def test_corrupt_checkpoints_are_reported_and_skipped(tmp_path, caplog):
    cfg = compose_config("train", "experiment=debug", "collector.total_frames=64", "checkpoint.interval_frames=32")
    train(cfg, tmp_path)
    ckpt = tmp_path / "checkpoints"
    assert (ckpt / "training_state.prev.pt").exists()
    first = pd.read_csv(tmp_path / "metrics.csv")
    state = ckpt / "training_state.pt"
    state.write_bytes(state.read_bytes()[:1000])  # a torn write: the file's first kilobyte
    with caplog.at_level("INFO"):
        resumed = train(
            compose_config("train", "experiment=debug", "collector.total_frames=96", "resume=auto"), tmp_path
        )
    assert resumed["frames"] == 96
    # it went on from the previous good state (32 frames), not from scratch: the first run's rows up
    # to 32 frames are kept as they were, the later ones were written again
    assert f"resumed from {ckpt / 'training_state.prev.pt'} at 32 frames" in caplog.text
    again = pd.read_csv(tmp_path / "metrics.csv")
    keep = [c for c in first.columns if not c.startswith("time/")]
    pd.testing.assert_frame_equal(again[again.frames <= 32][keep], first[first.frames <= 32][keep])
    assert again.frames.tolist() == sorted(set(again.frames)) and again.frames.iloc[-1] == 96
    for name in ("training_state.pt", "training_state.prev.pt"):
        (ckpt / name).write_bytes(b"garbage")
    with pytest.raises(CheckpointError, match="corrupt or partial"):
        train(compose_config("train", "experiment=debug", f"resume={tmp_path}"), tmp_path / "other")


@pytest.mark.slow
def test_resume_reads_tensors_only_and_a_buffer_only_from_its_own_timeline(tmp_path, caplog):
    """Everything resume reads is loaded without unpickling code (a crafted pickle in any of them
    runs nothing), and the replay buffer comes back exactly, but only with the training state it
    was saved with."""
    from fishrl.replay import make_replay_buffer
    from fishrl.run.checkpoint import buffer_file, load_buffer

    run = tmp_path / "run"
    over = ("experiment=debug", "obs=state", "collector.total_frames=48", "checkpoint.interval_frames=16")
    train(compose_config("train", *over), run)
    ckpt = run / "checkpoints"
    assert sorted(p.name for p in ckpt.glob("buffer-*.pt")) == [buffer_file(32), buffer_file(48)]  # latest, previous
    saved = torch.load(ckpt / buffer_file(48), weights_only=True)
    assert saved["frames"] == 48 and saved["data"]["action"].shape == (48, 2)
    cfg = typed(compose_config("train", *over), "train")
    buffer = make_replay_buffer(cfg.buffer, tmp_path)
    assert load_buffer(ckpt, buffer, frames=48, name=buffer_file(48))
    torch.testing.assert_close(buffer.storage[:48]["action"], saved["data"]["action"])
    assert buffer.writer.state_dict() == saved["writer"]
    assert not load_buffer(ckpt, make_replay_buffer(cfg.buffer, tmp_path), 32, buffer_file(48))  # another timeline

    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    (ckpt / "buffer").mkdir()
    for name in (
        buffer_file(48),
        buffer_file(32),
        "buffer/prefetch.pkl",
        "training_state.prev.pt",
        "training_state.pt",
    ):
        torch.save({"format": "fishrl-training-state-v2", "payload": Evil()}, ckpt / name)
    crafted = make_replay_buffer(cfg.buffer, tmp_path)
    assert not load_buffer(ckpt, crafted, frames=48, name=buffer_file(48))  # refused, said, left empty
    assert "replay buffer not restored" in caplog.text and len(crafted) == 0 and not marker.exists()
    with pytest.raises(CheckpointError, match="no good checkpoint|corrupt or partial"):
        train(compose_config("train", *over, f"resume={run}"), tmp_path / "other")
    with pytest.raises(CheckpointError, match="no readable training state"):  # never a fresh start over it
        train(compose_config("train", *over, "resume=auto"), run)
    assert not marker.exists()


class _Killed(BaseException):
    """Stands for a SIGKILL at one stage of a checkpoint (nothing after it runs)."""


@pytest.mark.slow
@pytest.mark.parametrize("stage", ["policy", "buffer", "state", "cleanup", "torn"])
def test_a_kill_at_any_stage_of_a_checkpoint_resumes_one_whole_generation(tmp_path, monkeypatch, caplog, stage):
    """Each checkpoint is a generation (buffer file, then the training state naming it, then the
    cleanup): killed before, between or after those writes, resume finds a state and the buffer of
    the same frame count, never a mixture, and the run ends like a straight one."""
    import fishrl.agents.checkpoint as checkpoint_module
    import fishrl.run.checkpoint as resume_module

    run = tmp_path / "run"
    over = ("experiment=debug", "obs=state", "checkpoint.interval_frames=16", "logger.interval_frames=24")
    train(compose_config("train", *over, "collector.total_frames=32"), run)  # generations at 16 and 32
    writes = {"policy": checkpoint_module, "buffer": resume_module, "state": resume_module}
    if stage in writes:
        module, real = writes[stage], writes[stage].atomic_save

        def dies_on_its_file(obj, path):
            wanted = {"policy": "policy.pt", "buffer": "buffer-", "state": "training_state.pt"}[stage]
            if Path(path).name.startswith(wanted):
                raise _Killed
            return real(obj, path)

        monkeypatch.setattr(module, "atomic_save", dies_on_its_file)
    elif stage == "cleanup":
        monkeypatch.setattr(resume_module, "_named_buffer", lambda path: (_ for _ in ()).throw(_Killed()))
    if stage == "torn":  # the checkpoint at 48 completes, then its state file is torn: back to 32's generation
        train(compose_config("train", *over, "collector.total_frames=48", "resume=auto"), run)
        latest = run / "checkpoints" / "training_state.pt"
        latest.write_bytes(latest.read_bytes()[:100])
    else:
        with pytest.raises(_Killed):
            train(compose_config("train", *over, "collector.total_frames=48", "resume=auto"), run)
        monkeypatch.undo()
    loaded = resume_module.load_resume_state("auto", run)
    state = loaded[0]
    expect = 48 if stage == "cleanup" else 32
    assert state["counters"]["frames"] == expect
    named = torch.load(run / "checkpoints" / state["buffer_file"], weights_only=True)
    assert named["frames"] == expect
    caplog.clear()
    final = train(compose_config("train", *over, "collector.total_frames=64", "resume=auto"), run)
    assert "replay buffer not restored" not in caplog.text
    assert final["frames"] == 64 and final["updates"] == 64 - 8
    rows = [24, 32, 48, 64] if expect == 48 else [24, 32, 56, 64]  # as straight runs to `expect`, then to 64
    assert pd.read_csv(run / "metrics.csv").frames.tolist() == rows


@pytest.mark.slow
def test_a_full_disk_is_refused_before_the_write_and_the_last_checkpoint_stays(tmp_path, monkeypatch):
    """No space for a checkpoint (injected): a clear error naming the folder and the megabytes, the
    previous checkpoint intact, status.json failed; a memmap buffer too big for its disk is refused
    before training; a real ENOSPC mid-write names the file; a status on a full disk is still written."""
    import errno
    import shutil
    from types import SimpleNamespace

    import fishrl.agents.checkpoint as checkpoint_module
    from fishrl.run.checkpoint import DiskFullError, load_resume_state
    from fishrl.run.folder import read_status, write_status
    from fishrl.run.job import _run_job

    run = tmp_path / "run"
    over = ("experiment=debug", "obs=state", "checkpoint.interval_frames=16")
    train(compose_config("train", *over, "collector.total_frames=16"), run)
    real = shutil.disk_usage
    monkeypatch.setattr(shutil, "disk_usage", lambda p: real(p)._replace(free=1000))
    hc = SimpleNamespace(overrides=SimpleNamespace(task=["x=1"]))
    cfg = compose_config("train", *over, "collector.total_frames=32", "resume=auto")
    with pytest.raises(
        DiskFullError, match=r"the checkpoint at 32 frames needs ~0\.\d+ MB in .*checkpoints, which has 0\.0 MB free"
    ):
        _run_job(lambda c, d: train(c, d), cfg, run, hc, multirun=False)
    assert read_status(run)["status"] == "failed" and "DiskFullError" in (run / "error.txt").read_text()
    assert load_resume_state("auto", run)[0]["counters"]["frames"] == 16
    policy = torch.load(run / "checkpoints" / "policy.pt", weights_only=True)
    assert policy["meta"]["frames"] == 16  # one generation: the policy was not written ahead of the state
    with pytest.raises(DiskFullError, match="buffer.storage=memmap with buffer.size=1000 needs"):
        train(compose_config("train", *over, "buffer=memmap", "buffer.size=1000"), tmp_path / "memmap")
    assert not (tmp_path / "memmap" / "metrics.csv").exists()
    monkeypatch.undo()

    def full(obj, f):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(checkpoint_module.torch, "save", full)
    with pytest.raises(
        OSError, match=r"no space left on the device for .*policy.pt \(the file it replaces is intact\)"
    ):
        train(compose_config("train", *over, "collector.total_frames=32", "resume=auto"), run)
    monkeypatch.undo()
    assert load_resume_state("auto", run)[0]["counters"]["frames"] == 16
    import fishrl.run.folder as folder_module

    def no_space(*_):
        raise OSError(errno.ENOSPC, "full")

    monkeypatch.setattr(folder_module, "atomic_write_text", no_space)  # the status file's atomic write
    write_status(run, "failed", error="OSError: no space")
    assert read_status(run) == {"status": "failed", "error": "OSError: no space"}


def test_the_disk_check_of_a_memmap_buffer_counts_what_its_files_hold_and_exact_space_suffices(tmp_path, monkeypatch):
    """A resumed memmap buffer rewrites its own files: only the rest of its size must be free. And
    a write that needs exactly the free bytes goes ahead."""
    import fishrl.run.checkpoint
    from fishrl.config import BufferConfig
    from fishrl.run.checkpoint import DiskFullError, require_memmap_space, require_space

    monkeypatch.setattr(fishrl.run.checkpoint, "free_bytes", lambda folder: (folder, 500_000))
    cfg = BufferConfig(size=1000, storage="memmap", scratch_dir=str(tmp_path / "buffer"))
    with pytest.raises(DiskFullError, match="needs ~1.0 MB .* 0.5 MB free"):
        require_memmap_space(cfg, tmp_path, per_transition=1000)  # 1 MB into 0.5 MB
    (tmp_path / "buffer").mkdir()
    (tmp_path / "buffer" / "observation.memmap").write_bytes(os.urandom(600_000))  # allocated, not sparse
    require_memmap_space(cfg, tmp_path, per_transition=1000)  # 0.4 MB more: fits
    require_space(tmp_path, 500_000, "exactly the free space")
    with pytest.raises(DiskFullError):
        require_space(tmp_path, 500_001, "one byte more")


def test_a_buffer_file_the_training_state_names_but_the_disk_lacks_is_said_and_skipped(tmp_path, caplog):
    from fishrl.config import BufferConfig
    from fishrl.replay import make_replay_buffer
    from fishrl.run.checkpoint import load_buffer

    buffer = make_replay_buffer(BufferConfig(size=10), tmp_path)
    assert not load_buffer(tmp_path, buffer, frames=48, name="buffer-000000000048.pt")
    assert "buffer-000000000048.pt is missing" in caplog.text and len(buffer) == 0


@pytest.mark.parametrize(
    ("counter", "value"), [("frames", -100), ("frames", 10**18), ("updates", 1.5), ("frames", None)]
)
def test_a_training_state_with_counters_that_are_not_counts_is_refused_naming_it(tmp_path, counter, value):
    from fishrl.agents import CheckpointError
    from fishrl.run.checkpoint import check_counters

    with pytest.raises(CheckpointError, match=rf"{tmp_path}.*counters.{counter} = "):
        check_counters({"frames": 48, "updates": 40, counter: value}, tmp_path)
    with pytest.raises(CheckpointError, match=rf"{tmp_path}.*not its contents \(KeyError"):
        from fishrl.run.checkpoint import restore_training_state

        restore_training_state(({"format": "x"}, tmp_path), None, None, {}, {})


@pytest.mark.parametrize("problem", ["missing", [1, 2]], ids=["no_problem", "a_list"])
def test_a_training_state_without_its_problem_record_is_torn_not_resumed_unchecked(tmp_path, problem):
    """Every training state records the problem it was trained on (`TrainConfig.problem`): one
    without it, or with something else in its place, is refused naming the file, not resumed with
    the check skipped."""
    from fishrl.agents import CheckpointError
    from fishrl.run.checkpoint import check_state

    state = {"counters": {"frames": 48, "updates": 40}, "signature": {"a": 1}}
    if problem != "missing":
        state["problem"] = problem
    now = {"fish": {"M_f": 1}}
    assert check_state({**state, "problem": now}, tmp_path, {"a": 1}, now) == state["counters"]
    with pytest.raises(CheckpointError, match=rf"{tmp_path} holds no record of the problem"):
        check_state(state, tmp_path, {"a": 1}, now)
