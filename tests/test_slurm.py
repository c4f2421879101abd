"""Sweeps on a real one-node SLURM cluster (tools/slurm_local.sh): Hydra's submitit launcher, as a lab runs it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _slurm_local(action: str) -> subprocess.CompletedProcess:
    script = str(ROOT / "tools" / "slurm_local.sh")
    return subprocess.run(["bash", script, action], capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def slurm():
    """The cluster's partition, up (installing Debian's slurm-wlm and munge where missing, as root);
    the daemons this fixture started are stopped after the module's tests."""
    was_up = _slurm_local("status").returncode == 0
    up = _slurm_local("up")
    if up.returncode == 3:  # not root and not installed, or no package source
        pytest.skip(f"no SLURM here and none can be installed: {up.stderr.strip()}")
    assert up.returncode == 0, up.stdout + up.stderr
    yield "local"
    if not was_up:
        _slurm_local("down")


@pytest.mark.slow
def test_a_two_seed_sweep_runs_as_slurm_jobs_and_is_reported_as_a_local_one(slurm, tmp_path):
    sweep = tmp_path / "sweep"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "seed=0,1", "hydra/launcher=submitit_slurm"]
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
    report = subprocess.run([str(BIN / "fishrl-report"), str(sweep)], capture_output=True, text=True, timeout=300)
    assert report.returncode == 0 and "2 jobs: 2 complete, 0 failed" in report.stdout, report.stderr
