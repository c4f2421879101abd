"""Run folders: a physics fault is never a
success, a kill never empties the log, a run folder is its own, and resume keeps its word."""

from __future__ import annotations

import json
import math
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import forkcli
import numpy as np
import pandas as pd
import pytest
import torch
from tensordict import TensorDict

from fishrl.errors import RunFileError
from fishrl.eval.metrics import validation_score, yaw_grid_summary
from fishrl.eval.policies import baseline_policy
from fishrl.eval.suites import line, waypoints, yaw_grid, yaw_manoeuvre
from fishrl.run.folder import RunLock, refuse_links
from fishrl.run.tracking import MetricsLog

BIN = Path(sys.executable).parent


# ------------------------------------------------------------------ item 1: a fault is a failure
def _nan_policy(td: TensorDict) -> torch.Tensor:
    """What a policy with NaN weights (or the baseline with v_max = nan) emits."""
    return torch.full((td.batch_size[0], 2), float("nan"))


def test_a_physics_fault_is_never_scored_as_a_settled_manoeuvre():
    table, roll = yaw_manoeuvre(baseline_policy(v_max=float("nan")), duration_s=5.0)
    assert roll.faulted.all()
    row = table.iloc[0]
    assert row.faulted and not row.settled and math.isnan(row.settling_time_s) and math.isnan(row.sse_mean_deg)


def test_a_faulted_grid_target_reads_as_failed_in_the_table_the_summary_and_the_validation_score():
    table, _ = yaw_grid(_nan_policy, duration_s=5.0, step_deg=90.0, hold_window_s=2.0)
    assert table.faulted.all() and not table.settled.any()
    assert np.isinf(table.mean_abs_error_deg).all() and np.isinf(table.last_abs_max_deg).all()
    summary = yaw_grid_summary(table)
    assert summary["faulted"] == len(table) and summary["settled"] == 0 and summary["held_5deg_last"] == 0
    assert validation_score(summary) == -math.inf
    assert validation_score(summary, "hold") == -math.inf


def test_a_faulted_line_start_is_the_worst_and_a_faulted_route_stops_counting_at_the_fault():
    lines, _ = line(_nan_policy, duration_s=5.0)
    assert lines.faulted.all() and np.isinf(lines.final_abs_cte_cm).all()
    route, roll = waypoints(_nan_policy, duration_s=5.0)
    assert roll.faulted.all() and route.empty


def test_train_success_does_not_count_episodes_a_fault_ended():
    from fishrl.collect import batch_stats
    from fishrl.reward import TERMS

    n = 4
    fault = torch.tensor([True, True, False, False])
    info = {f"reward_{t}": torch.zeros(n) for t in TERMS} | {"physics_fault": fault}
    nxt = {
        "done": torch.ones(n, 1, dtype=torch.bool),
        "terminated": torch.tensor([[True], [True], [True], [False]]),
        "reward": torch.zeros(n, 1),
        "episode_reward": torch.zeros(n, 1),
        "step_count": torch.ones(n, 1),
        "info": info,
    }
    stats = batch_stats(TensorDict({"next": nxt}, batch_size=[n]))
    assert stats["train/success"] == 0.25  # the one episode that ended on its target, not the two faults
    assert stats["train/physics_faults"] == 2


# ------------------------------------------------------------------ item 2: the metrics log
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


def _debug_cmd(run_dir: Path, *extra: str, log_every: int = 8) -> list[str]:
    return [
        str(BIN / "fishrl-train"),
        "experiment=debug",
        "obs=state",
        "collector.total_frames=320",
        "checkpoint.interval_frames=16",
        f"logger.interval_frames={log_every}",
        "progress_bar=false",
        f"hydra.run.dir={run_dir}",
        *extra,
    ]


def _state_frames(run_dir: Path) -> int:
    try:
        return int(torch.load(run_dir / "checkpoints" / "training_state.pt", weights_only=True)["counters"]["frames"])
    except Exception:  # noqa: BLE001 - mid-write or absent
        return 0


@pytest.mark.slow
def test_sigkill_loop_during_metrics_writes_then_the_same_command_finishes_with_every_row_once(tmp_path):
    """Kill the run at random instants (with a row every 8 frames, many land in a metrics write),
    each time running the same command again; the last run finishes with every row exactly once.
    Each kill comes once the checkpoint has passed a frame count well short of the end (so a fast
    machine cannot finish first), after a random delay shorter than a few batches; the process is
    frozen while that is checked, so it is killed where it was seen."""
    run_dir = tmp_path / "run"
    cmd = _debug_cmd(run_dir)
    rng = random.Random(0)
    for target in (64, 128, 192):  # of 320 frames
        proc = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 900
        while _state_frames(run_dir) < target and proc.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(rng.uniform(0.0, 0.1))
        os.kill(proc.pid, signal.SIGSTOP)
        assert proc.poll() is None and _state_frames(run_dir) < 320, "the run ended before its kill"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        assert pd.read_csv(run_dir / "metrics.csv").frames.is_monotonic_increasing  # readable after every kill
    result = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "holds this run's checkpoint: resuming it" in result.stdout + result.stderr
    assert pd.read_csv(run_dir / "metrics.csv").frames.tolist() == list(range(8, 321, 8))
    assert _state_frames(run_dir) == 320


# ------------------------------------------------------------------ item 3: symlinks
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
    result = forkcli.run(_debug_cmd(run), cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert result.returncode != 0 and "holds symbolic links" in result.stdout + result.stderr
    assert victim.read_text() == "keep\n"
    assert not (run / "checkpoints").exists() and not (run / "status.json").exists()


# ------------------------------------------------------------------ item 4: lock first, then write
@pytest.mark.slow
def test_a_refused_second_trainer_leaves_the_live_runs_hydra_files_alone(tmp_path):
    run = tmp_path / "run"
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "overrides.yaml").write_text("- the=live_run\n")
    (run / ".hydra" / "config.yaml").write_text("live: true\n")
    with RunLock(run):  # this process is the live trainer
        result = forkcli.run(
            _debug_cmd(run, "seed=7", "agent.lr_actor=0.5"), cwd=tmp_path, capture_output=True, text=True, timeout=900
        )
    assert result.returncode != 0 and "is in use by another training process" in result.stdout + result.stderr
    assert (run / ".hydra" / "overrides.yaml").read_text() == "- the=live_run\n"
    assert (run / ".hydra" / "config.yaml").read_text() == "live: true\n"


# ------------------------------------------------------------------ resume keeps its word
def _stop_with_sigterm(cmd: list[str], cwd: Path, run: Path, at_frames: int = 48) -> int:
    proc = forkcli.popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 900
    while _state_frames(run) < at_frames and proc.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before the signal; make it longer"
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=360)
    assert json.loads((run / "status.json").read_text())["status"] == "stopped"
    return _state_frames(run)


@pytest.mark.slow
def test_sigterm_then_the_same_command_resumes_and_another_command_cannot_replace_the_checkpoint(tmp_path):
    run = tmp_path / "run"
    cmd = _debug_cmd(run)
    stopped_at = _stop_with_sigterm(cmd, tmp_path, run)
    assert 48 <= stopped_at < 320
    other = forkcli.run(_debug_cmd(run, "seed=3"), cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert other.returncode != 0 and "holds the checkpoint of another run" in other.stdout + other.stderr
    assert _state_frames(run) == stopped_at  # refused: the checkpoint is the stopped run's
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
    cmd = _debug_cmd(run, log_every=320)
    _stop_with_sigterm(cmd, tmp_path, run)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    resumed = forkcli.run([*cmd[:-1], f"resume={run}"], cwd=elsewhere, capture_output=True, text=True, timeout=1800)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert f"resume: continuing {run} in place" in resumed.stdout + resumed.stderr
    assert not (elsewhere / "outputs").exists()  # no second folder with half the history
    assert pd.read_csv(run / "metrics.csv").frames.tolist() == [320]
    assert json.loads((run / "status.json").read_text())["status"] == "complete"
    assert _state_frames(run) == 320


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


# ------------------------------------------------------------------ the gym env: copies and bounds
def test_the_gym_env_survives_pickle_and_deepcopy_and_the_copy_steps_as_the_original():
    import copy
    import pickle

    import gymnasium as gym

    import fishrl.envs  # noqa: F401 - registers the ids

    env = gym.make("fishrl/FishYaw-v0", obs="state")
    env.reset(seed=3)
    action = np.array([10.0, -5.0], dtype=np.float32)
    for clone in (copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
        mine, theirs = copy.deepcopy(env).step(action)[0], clone.step(action)[0]
        np.testing.assert_array_equal(mine, theirs)


def test_an_optional_plugin_whose_namespace_is_absent_counts_as_not_installed(monkeypatch):
    import importlib.util

    import test_sweeps

    def absent(name, *args):
        raise ModuleNotFoundError(f"No module named {name.split('.')[0]!r}")

    monkeypatch.setattr(importlib.util, "find_spec", absent)
    assert test_sweeps._installed("hydra_plugins.hydra_ray_launcher") is False


# ------------------------------------------------------------------ fishrl-figures with nothing to draw
def test_fishrl_figures_with_nothing_to_draw_exits_2_and_has_its_own_help(monkeypatch, capsys):
    from fishrl.cli import figures

    for argv in ([], ["out=somewhere"]):
        monkeypatch.setattr(sys, "argv", ["fishrl-figures", *argv])
        with pytest.raises(SystemExit) as info:
            figures()
        assert info.value.code == 2 and "nothing to draw" in capsys.readouterr().err
    monkeypatch.setattr(sys, "argv", ["fishrl-figures", "--help"])
    with pytest.raises(SystemExit) as info:
        figures()
    page = capsys.readouterr().out
    assert (
        info.value.code == 0
        and "results" in page
        and "never docs/" not in page
        and "default: this command's own" in page
    )


def test_fishrl_figures_default_output_is_not_the_committed_docs_folder():
    from omegaconf import OmegaConf

    assert OmegaConf.load(Path(__file__).resolve().parents[1] / "conf" / "figures.yaml").out is None


# ------------------------------------------------------------------ crafted files
def _policy_file(tmp_path: Path) -> Path:
    from fishrl.agents.checkpoint import save_policy
    from fishrl.agents.networks import PolicySpec, make_actor
    from fishrl.config import ActorConfig

    spec = PolicySpec(vector_dim=11, image_size=None, v_max=25.0, obs_mode="state", actor=ActorConfig(hidden=[8, 8]))
    path = tmp_path / "policy.pt"
    save_policy(path, make_actor(spec), spec)
    return path


CRAFTED_SPECS = {  # a spec field edited -> what the refusal says
    "pool_0": (("actor", "pool"), 0, "agent.actor.pool = 0 must be an integer >= 1"),
    "stride_0": (("actor", "stride"), 0, "agent.actor.stride = 0 must be an integer >= 1"),
    "v_max_text": (("v_max",), "abc", "spec.v_max = 'abc' must be a number of volts"),
    "head_xx": (("head",), "xx", "spec.head = 'xx'"),
    "vector_dim_2e8": (("vector_dim",), 200_000_000, "spec.vector_dim = 200000000 must be an integer in"),
    "kernel_1000": (("image_size",), 128, None),  # with the kernel below: a pixel spec whose CNN has no cell
}


@pytest.mark.parametrize(
    "craft", ["spec_missing_a_key", "spec_not_a_dict", "huge_hidden", "no_state_dict", *CRAFTED_SPECS]
)
def test_a_policy_file_with_the_right_tag_but_crafted_contents_is_a_checkpoint_error_naming_it(tmp_path, craft):
    """Each refused before anything is built from it (pool=0 and stride=0 divided by zero, v_max
    "abc" was a TypeError, vector_dim=2e8 asked for 25.6 GB)."""
    from fishrl.agents import CheckpointError, load_policy

    path = _policy_file(tmp_path)
    load_policy(path)  # the file as written loads
    data = torch.load(path, weights_only=True)
    said = "not a policy's contents"
    if craft == "spec_missing_a_key":
        del data["spec"]["vector_dim"]
    elif craft == "spec_not_a_dict":
        data["spec"] = [1, 2]
    elif craft == "huge_hidden":
        data["spec"]["actor"]["hidden"] = [70000, 70000]
        said = "declares a layer of width 70,000"
    elif craft == "no_state_dict":
        del data["state_dict"]
    else:
        keys, value, said = CRAFTED_SPECS[craft]
        node = data["spec"]
        for key in keys[:-1]:
            node = node[key]
        node[keys[-1]] = value
        if craft == "kernel_1000":
            data["spec"]["obs_mode"], data["spec"]["actor"]["kernel"] = "pixels", 1000
            said = "obs.size = 128 is too small for the actor's agent.actor.kernel = 1000"
    torch.save(data, path)
    with pytest.raises(CheckpointError, match=rf"{path}.*{said}"):  # refused before allocating, not after
        load_policy(path)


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

        restore_training_state(({"format": "x"}, tmp_path), None, None, {})


# ------------------------------------------------------------------ signals
def test_sighup_asks_the_loop_to_checkpoint_and_stop_like_sigterm():
    from fishrl.run.signals import StopOnSignal

    with StopOnSignal() as stop:
        os.kill(os.getpid(), signal.SIGHUP)
        time.sleep(0.05)
        assert stop.requested


def test_the_gym_env_refuses_non_finite_targets_and_poses_instead_of_returning_nan_observations():
    import gymnasium as gym

    import fishrl.envs  # noqa: F401 - registers the ids
    from fishrl.errors import ConfigError

    with pytest.raises(ConfigError, match=r"task.target_deg = nan"):
        gym.make("fishrl/FishYaw-v0", obs="state", task={"target_deg": float("nan")})
    env = gym.make("fishrl/FishYaw-v0", obs="state")
    with pytest.raises(ConfigError, match=r"reset option theta_star = inf must be a finite angle"):
        env.reset(options={"theta_star": float("inf")})
    way = gym.make("fishrl/FishWaypoints-v0", obs="state")
    with pytest.raises(ConfigError, match=r"reset option pose = \[nan, 0.0, 0.0\]: x and y must be finite"):
        way.reset(options={"pose": [float("nan"), 0.0, 0.0]})


# ------------------------------------------------------------------ status files and the report
def test_a_crafted_status_file_reads_as_no_status_and_a_torn_final_metrics_marks_its_report_row(tmp_path):
    from fishrl.report import collect
    from fishrl.run.folder import read_status

    for n, final in enumerate(['{"frames": 32, "train/updates": 24}', '{"frames": 3']):
        job = tmp_path / str(n)
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- seed={n}\n")
        (job / "status.json").write_text("[1, 2]" if n else '{"status": "complete"}')
        (job / "final_metrics.json").write_text(final)
    assert read_status(tmp_path / "1") == {}
    jobs = collect(tmp_path).set_index("job")
    assert jobs.loc["0", "frames"] == 32 and jobs.loc["0", "error"] == ""
    assert jobs.loc["1", "status"] == "unknown" and "unreadable final_metrics.json" in jobs.loc["1", "error"]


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


# ------------------------------------------------------------------ the saved buffer
def test_a_partly_filled_buffer_is_saved_as_its_transitions_not_its_whole_storage(tmp_path):
    from fishrl.config import BufferConfig
    from fishrl.replay import make_replay_buffer
    from fishrl.run.checkpoint import load_buffer, save_buffer

    buffer = make_replay_buffer(BufferConfig(size=1000), tmp_path)
    frames = TensorDict({"pixels": torch.ones(10, 64, 64, dtype=torch.uint8)}, batch_size=[10])
    buffer.extend(frames)
    path = save_buffer(tmp_path, buffer, frames=10)
    assert path.stat().st_size < 3 * 10 * 64 * 64  # ~41 KB of images, not the 4 MB storage
    again = make_replay_buffer(BufferConfig(size=1000), tmp_path)
    assert load_buffer(tmp_path, again, frames=10) and len(again) == 10
    assert torch.equal(again.storage[:10]["pixels"], frames["pixels"])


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


def _signal_a_long_evaluation(out: Path, sig: signal.Signals, returncode: int | None = None) -> tuple[list, str]:
    """An hour-long fishrl-eval into `out`, sent `sig` once its status says running -> (its command,
    its stderr); with `returncode`, the exit code it must end with."""
    cmd = [str(BIN / "fishrl-eval"), "policy=baseline", "eval=yaw_grid", "eval.duration_s=3600", f"hydra.run.dir={out}"]
    proc = forkcli.popen(cmd, cwd=out.parent, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 900
    while not (out / "status.json").exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the evaluation ended before the signal"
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
    deadline = time.time() + 900
    while not list(sweep.glob("0_*/metrics.csv")) and proc.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the sweep ended before the signal"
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
