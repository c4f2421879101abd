"""fishrl.run.tracking: the metrics log is whole after any kill or failed write, the learning curve
and the trackers stay inside the run folder."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import time

import forkcli
import pandas as pd
import pytest
from conftest import checkpoint_frames, compose_config, debug_train_cmd, wait_for

from fishrl.errors import RunFileError
from fishrl.run.tracking import MetricsLog
from fishrl.train import train


@pytest.mark.slow
def test_logging_more_often_than_learning_starts_does_not_crash_the_learning_curve(tmp_path):
    """logger.interval_frames=8 with 32 random warm-up frames: the first rows have no losses yet."""
    final = train(
        compose_config("train", "experiment=debug", "logger.interval_frames=8", "collector.init_random_frames=32"),
        tmp_path,
    )
    assert final["frames"] == 96 and (tmp_path / "learning_curve.png").exists()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["../../escaped", "${oc.env:HOME}"])
def test_tracker_names_cannot_write_outside_the_run_folder(tmp_path, name):
    run = tmp_path / "a" / "b" / "run"
    train(compose_config("train", "experiment=debug", "collector.total_frames=16", f"name={name}"), run)
    written = {p.resolve() for p in tmp_path.rglob("*")}
    assert written and all(str(p).startswith(str(run.resolve())) or p in run.resolve().parents for p in written)
    logged = [p for p in (run / "torchrl").iterdir() if p.is_dir()]  # the tracker wrote here, nowhere else
    assert len(logged) == 1 and (logged[0] / "scalars").is_dir() and "/" not in logged[0].name


# ------------------------------------------------------------------ the metrics log
def test_the_metrics_log_never_leaves_an_empty_or_partial_file_when_its_write_fails(tmp_path, monkeypatch):
    log = MetricsLog(tmp_path)
    log.log({"a": 1.0}, 8)
    before = (tmp_path / "metrics.csv").read_text()

    def killed(*args, **kwargs):  # the process dies between writing the new table and the rename
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", killed)
    with pytest.raises(KeyboardInterrupt):
        log.log({"a": 2.0}, 16)
    assert (tmp_path / "metrics.csv").read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.csv"]  # no temporary file left behind


def test_an_empty_metrics_file_is_an_empty_log_and_a_foreign_one_is_refused_naming_it(tmp_path):
    (tmp_path / "metrics.csv").write_text("")
    assert MetricsLog(tmp_path).rows == []
    for text in ("a,b\n1,2\n", "frames,x\nabc,1\n"):
        (tmp_path / "metrics.csv").write_text(text)
        with pytest.raises(RunFileError, match=r"metrics.csv has no numeric 'frames' column.*move it aside"):
            MetricsLog(tmp_path)
        assert (tmp_path / "metrics.csv").read_text() == text  # refused, not overwritten


@pytest.mark.slow
def test_sigkill_loop_during_metrics_writes_then_the_same_command_finishes_with_every_row_once(tmp_path):
    """Kill the run at random instants (with a row every 8 frames, many land in a metrics write),
    each time running the same command again; the last run finishes with every row exactly once.
    Each kill comes once the checkpoint has passed a frame count well short of the end (so a fast
    machine cannot finish first), after a random delay shorter than a few batches; the process is
    frozen while that is checked, so it is killed where it was seen."""
    run_dir = tmp_path / "run"
    cmd = debug_train_cmd(run_dir)
    rng = random.Random(0)
    for target in (64, 128, 192):  # of 320 frames
        proc = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        reached = lambda at=target: checkpoint_frames(run_dir) >= at  # noqa: E731 - bound now, called at once
        wait_for(reached, proc=proc, every=0.01, what=f"a checkpoint at {target} frames")
        time.sleep(rng.uniform(0.0, 0.1))
        os.kill(proc.pid, signal.SIGSTOP)
        assert proc.poll() is None and checkpoint_frames(run_dir) < 320, "the run ended before its kill"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        assert pd.read_csv(run_dir / "metrics.csv").frames.is_monotonic_increasing  # readable after every kill
    result = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "holds this run's checkpoint: resuming it" in result.stdout + result.stderr
    assert pd.read_csv(run_dir / "metrics.csv").frames.tolist() == list(range(8, 321, 8))
    assert checkpoint_frames(run_dir) == 320


def test_a_full_disk_at_the_learning_curve_is_a_warning_not_the_end_of_the_run(tmp_path, monkeypatch, caplog):
    import errno

    from matplotlib.figure import Figure

    from fishrl.run.tracking import plot_learning_curve

    pd.DataFrame({"frames": [8, 16], "train/episode_reward": [-1.0, -0.5]}).to_csv(tmp_path / "m.csv", index=False)

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", full)
    assert plot_learning_curve(tmp_path / "m.csv", tmp_path / "curve.png") is None
    assert "curve.png not drawn: no space left on the device" in caplog.text


def test_the_learning_curve_is_redrawn_at_most_every_plot_interval_and_always_when_forced(tmp_path, monkeypatch):
    """A row every few frames redrew the curve every time (~1 s of matplotlib each: 80 % of a debug
    run); `logger.plot_interval_s` spaces the drawings, the end of a run always draws."""
    import fishrl.run.tracking as tracking

    clock = [100.0]
    drawn = []
    monkeypatch.setattr("time.monotonic", lambda: clock[0])
    monkeypatch.setattr(tracking, "plot_learning_curve", lambda csv, png: drawn.append(clock[0]))
    plot = tracking.CurvePlotter(tmp_path, interval_s=60.0)  # made at t = 100
    for t in (100.0, 130.0, 159.0, 161.0, 170.0, 220.0, 222.0):
        clock[0] = t
        plot()
    clock[0] = 223.0
    plot(force=True)
    assert drawn == [161.0, 222.0, 223.0]
    tracking.CurvePlotter(tmp_path, interval_s=0.0)()  # 0: at every row, the first included
    assert len(drawn) == 4


# ------------------------------------------------------------------ plain logs
def test_torchrls_coloured_console_lines_are_plain_when_stdout_is_not_a_terminal():
    import io
    import logging

    import torchrl  # noqa: F401 - installs its coloured handler

    from fishrl.run.tracking import plain_torchrl_logs

    handlers = logging.getLogger("torchrl").handlers
    assert handlers
    record = logging.LogRecord("torchrl", logging.INFO, __file__, 1, "Initialized storage", None, None)
    plain_torchrl_logs(io.StringIO())  # a file, not a terminal
    assert all("\x1b" not in h.format(record) for h in handlers)
