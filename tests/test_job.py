"""fishrl.run.job: the Hydra job's skip / resume / refuse policy: a refused command leaves the run it
names as it was; the same command resumes it in place."""

from __future__ import annotations

import json
import signal
import subprocess
from pathlib import Path

import forkcli
import pandas as pd
import pytest
from conftest import checkpoint_frames, debug_train_cmd, wait_for

from fishrl.run.folder import RunLock


# ------------------------------------------------------------------ lock first, then write
@pytest.mark.slow
def test_a_refused_second_trainer_leaves_the_live_runs_hydra_files_alone(tmp_path):
    run = tmp_path / "run"
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "overrides.yaml").write_text("- the=live_run\n")
    (run / ".hydra" / "config.yaml").write_text("live: true\n")
    with RunLock(run):  # this process is the live trainer
        result = forkcli.run(
            debug_train_cmd(run, "seed=7", "agent.lr_actor=0.5"),
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=900,
        )
    assert result.returncode != 0 and "is in use by another training process" in result.stdout + result.stderr
    assert (run / ".hydra" / "overrides.yaml").read_text() == "- the=live_run\n"
    assert (run / ".hydra" / "config.yaml").read_text() == "live: true\n"


# ------------------------------------------------------------------ resume keeps its word
def _stop_with_sigterm(cmd: list[str], cwd: Path, run: Path, at_frames: int = 48) -> int:
    proc = forkcli.popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def checkpointed() -> bool:
        """a checkpoint at the signal's frames"""
        return checkpoint_frames(run) >= at_frames

    wait_for(checkpointed, proc=proc, every=0.02)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=360)
    assert json.loads((run / "status.json").read_text())["status"] == "stopped"
    return checkpoint_frames(run)


@pytest.mark.slow
def test_sigterm_then_the_same_command_resumes_and_another_command_cannot_replace_the_checkpoint(tmp_path):
    run = tmp_path / "run"
    cmd = debug_train_cmd(run)
    stopped_at = _stop_with_sigterm(cmd, tmp_path, run)
    assert 48 <= stopped_at < 320
    other = forkcli.run(debug_train_cmd(run, "seed=3"), cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert other.returncode != 0 and "holds the checkpoint of another run" in other.stdout + other.stderr
    assert checkpoint_frames(run) == stopped_at  # refused: the checkpoint is the stopped run's
    same = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert same.returncode == 0, same.stderr[-2000:]
    assert "holds this run's checkpoint: resuming it" in same.stdout + same.stderr
    assert pd.read_csv(run / "metrics.csv").frames.tolist() == list(range(8, 321, 8))  # none lost, none twice
    assert json.loads((run / "status.json").read_text())["status"] == "complete"
    again = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=900)  # complete: no more
    assert again.returncode == 0 and "nothing to train" in again.stdout + again.stderr
    assert pd.read_csv(run / "metrics.csv").frames.tolist() == list(range(8, 321, 8))


@pytest.mark.slow
def test_resume_of_a_run_folder_continues_in_that_folder_and_logs_the_rows_of_a_straight_run(tmp_path):
    """One row at 320 frames, as a straight run logs: the stop (at 48 to 320) writes no row of its
    own, its partial row's data waits in the checkpoint."""
    run = tmp_path / "run"
    cmd = debug_train_cmd(run, log_every=320)
    _stop_with_sigterm(cmd, tmp_path, run)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    resumed = forkcli.run([*cmd[:-1], f"resume={run}"], cwd=elsewhere, capture_output=True, text=True, timeout=1800)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert f"resume: continuing {run} in place" in resumed.stdout + resumed.stderr
    assert not (elsewhere / "outputs").exists()  # no second folder with half the history
    assert pd.read_csv(run / "metrics.csv").frames.tolist() == [320]
    assert json.loads((run / "status.json").read_text())["status"] == "complete"
    assert checkpoint_frames(run) == 320


def test_resume_in_place_says_in_place_when_the_run_dir_given_is_the_run_itself(tmp_path, capsys):
    from fishrl.cli import resume_in_place

    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    assert resume_in_place([f"resume={run}"]) == ["resume=auto", f"hydra.run.dir={run}"]
    assert f"continuing {run} in place" in capsys.readouterr().err
    same = [f"resume={run}", f"hydra.run.dir={tmp_path}/./run/"]  # the same folder, spelt otherwise
    assert resume_in_place(same) == same
    assert f"continuing {run} in place" in capsys.readouterr().err
    other = [f"resume={run}", f"hydra.run.dir={tmp_path / 'copy'}"]
    assert resume_in_place(other) == other
    assert "a separate folder" in capsys.readouterr().err


# ------------------------------------------------------------------ resuming a finished run
def test_resume_auto_of_a_finished_run_trains_nothing_and_logs_no_extra_row(tmp_path):
    from conftest import compose_config

    from fishrl.train import train

    overrides = ["experiment=debug", "obs=state", "collector.total_frames=32", "logger.interval_frames=8"]
    first = train(compose_config("train", *overrides), tmp_path)
    rows = (tmp_path / "metrics.csv").read_text()
    again = train(compose_config("train", *overrides, "resume=auto"), tmp_path)
    assert again["frames"] == first["frames"] == 32 and again["updates"] == first["updates"]
    assert (tmp_path / "metrics.csv").read_text() == rows
