"""Sweeps on a real one-node SLURM cluster (tools/slurm_local.sh): Hydra's submitit launcher, as a lab runs it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import wait_for

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _slurm_local(action: str) -> subprocess.CompletedProcess:
    script = str(ROOT / "tools" / "slurm_local.sh")
    return subprocess.run(["bash", script, action], capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def slurm() -> str:
    """The cluster's partition, up (installing Debian's slurm-wlm and munge where missing, as root).
    It stays up after the tests, for every worker that uses it: `tools/slurm_local.sh down` stops it."""
    up = _slurm_local("up")
    if up.returncode == 3:  # not root and not installed, or no package source
        pytest.skip(f"no SLURM here and none can be installed: {up.stderr.strip()}")
    assert up.returncode == 0, up.stdout + up.stderr
    return "local"


def test_the_slurm_launcher_asks_for_the_presets_threads_memory_and_time():
    """hydra/launcher=slurm: cpus_per_task is the run's torch_threads, memory and --time its
    `cluster` group's, which a preset sets (hold_pixels: 2 threads, 20 GB, 180 min) and a command
    line overrides; a job past its time is submitted again (max_num_timeout) to resume."""
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    import fishrl.config  # noqa: F401 - the schemas in Hydra's ConfigStore

    def launcher(*overrides: str):
        GlobalHydra.instance().clear()
        with initialize_config_module("fishrl.conf", version_base="1.3"):
            cfg = compose("train", overrides=["hydra/launcher=slurm", *overrides], return_hydra_config=True)
        GlobalHydra.instance().clear()
        return cfg.hydra.launcher

    pixels = launcher("experiment=hold_pixels")
    assert (pixels.cpus_per_task, pixels.mem_gb, pixels.timeout_min) == (2, 20, 180)
    assert pixels.max_num_timeout > 0 and pixels.signal_delay_s > 0
    state = launcher("experiment=hold", "cluster.time_limit_min=5", "torch_threads=2")
    assert (state.cpus_per_task, state.mem_gb, state.timeout_min) == (2, 4, 5)


@pytest.mark.slow
@pytest.mark.cluster
def test_slurm_sweep_of_two_seeds_runs_as_jobs_and_is_reported_as_a_local_one(slurm, tmp_path):
    """Through hydra/launcher=slurm: the jobs ask SLURM for the debug preset's resources; their
    evaluations run as SLURM jobs too, and the figures pool the seeds as a local sweep's."""
    sweep = tmp_path / "sweep"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "seed=0,1", "hydra/launcher=slurm"]
    cmd += [f"hydra.launcher.partition={slurm}", f"hydra.sweep.dir={sweep}"]
    done = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=900)
    out = done.stdout + done.stderr
    assert done.returncode == 0, out[-4000:]
    assert "Bypassing sacct error" not in out  # a cluster without accounting: said by squeue, not warned each poll
    statuses = [json.loads(p.read_text()) for p in sorted(sweep.glob("*/status.json"))]
    assert [s["status"] for s in statuses] == ["complete", "complete"]
    assert sorted(o for s in statuses for o in s["overrides"] if o.startswith("seed=")) == ["seed=0", "seed=1"]
    logs = sorted((sweep / ".submitit").glob("*/*_log.out"))  # what SLURM's jobs wrote: they ran there
    assert len(logs) == 2
    (script,) = (sweep / ".submitit").glob("*/*_submission.sh")  # what was asked of SLURM: debug's
    asked = script.read_text()
    assert all(f"#SBATCH {flag}\n" in asked for flag in ("--cpus-per-task=1", "--mem=2GB", "--time=10")), asked
    report = subprocess.run([str(BIN / "fishrl-report"), str(sweep)], capture_output=True, text=True, timeout=300)
    assert report.returncode == 0 and "2 jobs: 2 complete, 0 failed" in report.stdout, report.stderr

    # their evaluation as SLURM jobs too, then the figures pool the two seeds under one label
    runs = ",".join(f'"{p.parent}"' for p in sorted(sweep.glob("*/status.json")))
    evals = tmp_path / "evals"
    cmd = [str(BIN / "fishrl-eval"), "-m", f"policy={runs}", "label=card", "eval=yaw_grid", "eval.step_deg=90"]
    cmd += ["hydra/launcher=submitit_slurm", f"hydra.launcher.partition={slurm}", f"hydra.sweep.dir={evals}"]
    done = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, (done.stdout + done.stderr)[-4000:]
    results = sorted(str(p.parent) for p in evals.glob("*/eval_meta.json"))
    assert len(results) == 2 and len(list((evals / ".submitit").glob("*/*_log.out"))) == 2
    cmd = [str(BIN / "fishrl-figures"), f"results=[{','.join(results)}]", f"out={tmp_path / 'figures'}"]
    figures = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert figures.returncode == 0, figures.stderr[-3000:]
    table = (tmp_path / "figures" / "paper_comparison.md").read_text()
    assert "(n = 2)" in table and "_seed0" not in table.split("\n")[2]  # one column: the seeds pooled


@pytest.mark.slow
@pytest.mark.cluster
def test_slurm_requeue_mid_run_resumes_in_its_folder_and_the_sweep_waits_for_it(slurm, tmp_path):
    """`scontrol requeue` mid-run (as a preemption does): the job checkpoints on SLURM's SIGTERM and
    leaves no result, SLURM runs it again, it resumes in its folder, and the launcher collects the
    resumed run's result and exits 0; every metrics row is there once and the card lists both
    sittings; its rows are an uninterrupted run's (debug logs every 16 frames)."""
    sweep = tmp_path / "sweep"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "obs=state", "collector.total_frames=8000", "seed=0"]
    cmd += ["hydra/launcher=submitit_slurm", f"hydra.launcher.partition={slurm}", f"hydra.sweep.dir={sweep}"]
    sweep_run = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:

        def logging_rows():
            """the job's first logged rows"""
            logs = list(sweep.glob("*/metrics.csv"))
            return logs[0].parent if logs and len(logs[0].read_text().splitlines()) > 50 else None

        run = wait_for(logging_rows, timeout=300, every=0.5)
        job = _job_id(sweep)
        subprocess.run(["scontrol", "requeue", job], check=True, timeout=60)

        def stopped():
            """the job's checkpoint at SLURM's SIGTERM"""
            return json.loads((run / "status.json").read_text())["status"] == "stopped"

        wait_for(stopped, timeout=300, every=0.5)
        _start_pending_now(job)
        out, _ = sweep_run.communicate(timeout=600)
    finally:
        sweep_run.kill()
    assert sweep_run.returncode == 0, out[-4000:]
    assert json.loads((run / "status.json").read_text())["status"] == "complete"
    assert _logged_frames(run) == list(range(16, 8001, 16))  # each row once, none missing
    sittings = json.loads((run / "card.json").read_text())["sittings"]
    assert len(sittings) == 2 and 0 < sittings[1]["frames_at_start"] < 8000


def _logged_frames(run: Path) -> list[int]:
    return [int(line.split(",")[0]) for line in (run / "metrics.csv").read_text().splitlines()[1:]]


def _job_id(sweep: Path) -> str:
    (job,) = [p.name for p in (sweep / ".submitit").iterdir() if p.name.isdigit()]
    return job


def _start_pending_now(job: str) -> None:
    """Start the requeued job now, not after SLURM's two-minute requeue delay."""

    def pending():
        """the requeued job back in SLURM's queue"""
        state = subprocess.run(["squeue", "-h", "-j", job, "-o", "%T"], capture_output=True, text=True, timeout=60)
        return state.stdout.strip() == "PENDING"

    wait_for(pending, timeout=300, every=0.5)
    subprocess.run(["scontrol", "update", f"JobId={job}", "StartTime=now"], check=True, timeout=60)


@pytest.mark.slow
@pytest.mark.cluster
def test_slurm_time_limit_warning_checkpoints_and_the_job_comes_back_to_its_folder(slurm, tmp_path):
    """A job asking for SLURM's shortest --time (1 min) with the launcher's signal lead time: SLURM's
    SIGUSR2 stops it at its next step, checkpointed, submitit requeues it, and it resumes in its
    folder; the sweep collects it and exits 0. Its rows are an uninterrupted run's and its card
    lists both sittings. (The second sitting is given 10 min, so that the test ends.)"""
    sweep = tmp_path / "sweep"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "obs=state", "collector.total_frames=20000", "seed=0"]
    cmd += ["hydra/launcher=slurm", f"hydra.launcher.partition={slurm}", "cluster.time_limit_min=1"]
    cmd += ["hydra.launcher.signal_delay_s=10", f"hydra.sweep.dir={sweep}"]
    sweep_run = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:

        def stopped():
            """the job's checkpoint at SLURM's time-limit warning"""
            found = list(sweep.glob("*/status.json"))
            return found and json.loads(found[0].read_text())["status"] == "stopped" and found[0].parent

        run = wait_for(stopped, timeout=180, every=0.5)
        job = _job_id(sweep)
        _start_pending_now(job)
        subprocess.run(["scontrol", "update", f"JobId={job}", "TimeLimit=10"], check=True, timeout=60)
        out, _ = sweep_run.communicate(timeout=600)
    finally:
        sweep_run.kill()
    assert sweep_run.returncode == 0, out[-4000:]
    assert json.loads((run / "status.json").read_text())["status"] == "complete"
    assert _logged_frames(run) == list(range(16, 20001, 16))
    sittings = json.loads((run / "card.json").read_text())["sittings"]
    assert len(sittings) == 2 and 0 < sittings[1]["frames_at_start"] < 20000
    (log,) = (sweep / ".submitit").glob("*/*_log.err")
    assert "Caught signal SIGUSR2" in log.read_text() and "timed-out" in log.read_text()
