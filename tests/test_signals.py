"""fishrl.run.signals: a stop signal (SIGTERM, SIGHUP, Ctrl-C, a dead parent) checkpoints and says
"stopped"; the same command resumes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import forkcli
import pandas as pd
import pytest
import torch
from conftest import BIN, checkpoint_frames, debug_train_cmd, wait_for


def _logged_rows(run_dir: Path) -> int:
    """metrics.csv's rows so far (0 while it is absent or holds only its header)."""
    try:
        return max(len((run_dir / "metrics.csv").read_text().splitlines()) - 1, 0)
    except OSError:
        return 0


@pytest.mark.slow
def test_sigterm_checkpoints_and_exits_cleanly(tmp_path):
    run_dir = tmp_path / "run"
    proc = forkcli.popen(
        debug_train_cmd(
            run_dir, "collector.total_frames=100000", obs="pixels", frames=480, log_every=16, checkpoint_every=100000
        ),
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    wait_for(lambda: _logged_rows(run_dir), proc=proc, every=0.2, what="the first metrics row")
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=360)
    assert proc.returncode == 0, err[-2000:]
    frames = checkpoint_frames(run_dir)
    last_row = pd.read_csv(run_dir / "metrics.csv").frames.iloc[-1]
    assert frames > 0 and last_row % 16 == 0 and last_row <= frames < last_row + 16  # rows on the log grid only
    loop = torch.load(run_dir / "checkpoints" / "training_state.pt", weights_only=True)["loop"]
    assert loop["last"]["log"] == last_row and bool(loop["pending"]) == (frames > last_row)  # the rest, kept
    assert json.loads((run_dir / "status.json").read_text())["status"] == "stopped"  # a rerun resumes it


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"  # a zombie is gone too


@pytest.mark.slow
def test_killing_a_joblib_sweeps_parent_stops_its_workers_which_checkpoint_and_resume(tmp_path):
    """SIGKILL of the multirun's process: each joblib worker notices, checkpoints, says "stopped"
    and exits within seconds; the rerun resumes both jobs instead of skipping or racing them."""
    sweep = tmp_path / "sweep"
    cmd = [
        str(BIN / "fishrl-train"),
        "-m",
        "experiment=debug",
        "obs=state",
        "seed=0,1",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        f"hydra.sweep.dir={sweep}",
        "collector.total_frames=1200",
        "checkpoint.interval_frames=1200",
        "logger.interval_frames=200",
    ]
    parent = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # each worker is frozen once it has logged a row, so that neither can finish its 1200 frames
    # while the other starts or while its watchdog (EndWithParent, 1 s) has yet to notice the kill
    frozen: dict[Path, int] = {}
    deadline = time.time() + 900
    while len(frozen) < 2:
        assert time.time() < deadline, "the sweep did not start"
        for job in sweep.glob("[01]_*"):
            if job not in frozen and _logged_rows(job):
                frozen[job] = int((job / ".lock").read_text())
                os.kill(frozen[job], signal.SIGSTOP)
        time.sleep(0.05)
    jobs = sorted(frozen)
    workers = [frozen[j] for j in jobs]
    assert parent.pid not in workers and all(map(_alive, workers))
    assert all(json.loads((j / "status.json").read_text())["status"] == "running" for j in jobs)
    parent.kill()
    parent.wait()
    time.sleep(1.5)  # longer than the watchdog's poll: it sees the parent gone as soon as it wakes
    for pid in workers:
        os.kill(pid, signal.SIGCONT)

    def ended() -> bool:
        """the orphaned workers to end"""
        return not any(map(_alive, workers))

    wait_for(ended, timeout=120, every=0.2)
    for job in jobs:
        assert json.loads((job / "status.json").read_text())["status"] == "stopped"
        assert checkpoint_frames(job) > 0
    stopped_at = [checkpoint_frames(job) for job in jobs]
    rerun = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert rerun.returncode == 0, rerun.stderr[-2000:]
    for job, frames in zip(jobs, stopped_at):
        assert json.loads((job / "status.json").read_text())["status"] == "complete"
        assert f"at {frames} frames" in (job / "train.log").read_text()  # "resumed from ... at N frames"


# ------------------------------------------------------------------ signals
def test_sighup_asks_the_loop_to_checkpoint_and_stop_like_sigterm():
    from fishrl.run.signals import StopOnSignal

    with StopOnSignal() as stop:
        os.kill(os.getpid(), signal.SIGHUP)
        time.sleep(0.05)
        assert stop.requested


def _signal_a_long_evaluation(out: Path, sig: signal.Signals, returncode: int | None = None) -> tuple[list, str]:
    """An hour-long fishrl-eval into `out`, sent `sig` once its status says running -> (its command,
    its stderr); with `returncode`, the exit code it must end with."""
    cmd = [str(BIN / "fishrl-eval"), "policy=baseline", "eval=yaw_grid", "eval.duration_s=3600", f"hydra.run.dir={out}"]
    proc = forkcli.popen(cmd, cwd=out.parent, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for((out / "status.json").exists, proc=proc, what="the evaluation's status.json")
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=360)
    assert returncode is None or proc.returncode == returncode, err[-2000:]
    return cmd, err


@pytest.mark.slow
def test_fishrl_eval_stopped_by_sigterm_says_stopped_and_a_complete_rerun_drops_the_old_error(tmp_path):
    """fishrl-eval killed by SIGTERM left status.json "running"; a rerun that completes left the
    failed attempt's error.txt beside status "complete"."""
    out = tmp_path / "eval"
    cmd, err = _signal_a_long_evaluation(out, signal.SIGTERM)
    status = json.loads((out / "status.json").read_text())
    assert status["status"] == "stopped" and "SIGTERM" in status["reason"], err[-2000:]
    (out / "error.txt").write_text("an earlier attempt's traceback\n")
    short = [*cmd[:-2], "eval.duration_s=2", f"hydra.run.dir={out}"]
    again = forkcli.run(short, cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert again.returncode == 0, again.stderr[-2000:]
    assert json.loads((out / "status.json").read_text())["status"] == "complete" and not (out / "error.txt").exists()


@pytest.mark.slow
def test_ctrl_c_stops_a_whole_multirun_and_the_stopped_job_says_so(tmp_path):
    """Ctrl-C stopped only the current job (training checkpoints and stops on SIGINT), and Hydra
    started the next one."""
    sweep = tmp_path / "sweep"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "obs=state", "seed=0,1"]
    cmd += ["collector.total_frames=100000", "progress_bar=false", f"hydra.sweep.dir={sweep}"]
    proc = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for(lambda: list(sweep.glob("0_*/metrics.csv")), proc=proc, what="the first job's metrics")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=360)
    assert proc.returncode != 0, err[-2000:]
    (first,) = sweep.glob("0_*")
    assert json.loads((first / "status.json").read_text())["status"] == "stopped"  # a rerun resumes it
    assert not list(sweep.glob("1_*")), "the next job was started after Ctrl-C"


@pytest.mark.slow
def test_ctrl_c_during_an_evaluation_is_a_line_and_status_stopped_not_a_traceback(tmp_path):
    out = tmp_path / "eval"
    _, err = _signal_a_long_evaluation(out, signal.SIGINT, returncode=130)
    assert "interrupted (Ctrl-C)" in err and "Traceback" not in err, err[-2000:]
    assert json.loads((out / "status.json").read_text())["status"] == "stopped"
