"""Sweeps as a lab runs them: Hydra's launchers and Optuna over the training, a rerun that skips or
resumes, and the sweep scripts (reproduce, figures, failed jobs, shipping a run, scoring rounds)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import forkcli
import pandas as pd
import pytest
import torch
from conftest import compose_config

from fishrl.eval.metrics import yaw_grid_summary
from fishrl.eval_cli import run_eval
from fishrl.report import report

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
BIN = Path(sys.executable).parent


def _run(cmd: list[str], cwd: Path, timeout: int = 1800) -> subprocess.CompletedProcess:
    return forkcli.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def _run_sweep_script(script: str, *args: str, cwd: Path, timeout: int = 1800, **env: str):
    """`bash sweeps/<script> args...` with this venv's commands first on PATH (and `env` added)."""

    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", **env}
    cmd = ["bash", str(ROOT / "sweeps" / script), *args]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def _installed(module: str) -> bool:
    import importlib.util

    try:  # find_spec of a submodule imports its parent, which may itself be absent (no hydra_plugins)
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


RAY = pytest.param(
    "ray",
    marks=pytest.mark.skipif(not _installed("hydra_plugins.hydra_ray_launcher"), reason="the optional [ray] extra"),
)


@pytest.mark.slow
@pytest.mark.parametrize("launcher", ["joblib", "submitit_local", RAY])
def test_sweep_over_two_seeds_runs_and_is_reported(tmp_path, launcher):
    sweep = tmp_path / "sweep"
    cmd = [
        str(BIN / "fishrl-train"),
        "-m",
        "experiment=debug",
        "seed=0,1",
        f"hydra/launcher={launcher}",
        f"hydra.sweep.dir={sweep}",
        "collector.total_frames=32",
    ]
    if launcher == "joblib":
        cmd.append("hydra.launcher.n_jobs=2")
    if launcher == "ray":  # a local Ray instance of two CPUs, started and stopped by the launcher
        cmd.append("+hydra.launcher.ray.init.num_cpus=2")
    result = _run(cmd, tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    jobs, summary = report(sweep)
    assert len(jobs) == 2 and (jobs.status == "complete").all()
    assert sorted(jobs.seed.tolist()) == ["0", "1"]
    assert int(summary["frames:count"].iloc[0]) == 2 and summary["frames:mean"].iloc[0] == 32
    assert (sweep / "report.csv").exists() and (sweep / "report.png").exists()


def _free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture
def ray_cluster():
    """A one-node Ray cluster as `ray start --head` makes one (its own port and temp folder, so it
    neither meets nor stops another Ray on this machine); yields its address and its session folder,
    and is stopped after the test."""
    import shutil
    import tempfile

    if not _installed("hydra_plugins.hydra_ray_launcher"):
        pytest.skip("the optional [ray] extra is not installed (make venv installs it)")
    temp = Path(tempfile.mkdtemp(prefix="ray", dir="/tmp"))  # short: Ray's sockets live under it
    address = f"127.0.0.1:{_free_port()}"
    cmd = [str(BIN / "ray"), "start", "--head", "--block", f"--port={address.split(':')[1]}"]
    cmd += ["--node-ip-address=127.0.0.1", "--num-cpus=2", f"--temp-dir={temp}", "--include-dashboard=false"]
    cmd += ["--disable-usage-stats", f"--ray-client-server-port={_free_port()}"]
    env = {**os.environ, "RAY_ADDRESS": ""}
    head = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    try:
        deadline = time.monotonic() + 120
        status = None
        while time.monotonic() < deadline and head.poll() is None:
            status = subprocess.run([str(BIN / "ray"), "status", f"--address={address}"], capture_output=True)
            if status.returncode == 0:
                break
            time.sleep(1)
        assert status is not None and status.returncode == 0, "ray start --head did not come up"
        yield address, temp / "session_latest"
    finally:
        head.terminate()  # --block: ray start stops the node's processes as it ends
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            head.kill()
        shutil.rmtree(temp, ignore_errors=True)


@pytest.mark.slow
@pytest.mark.cluster
def test_ray_cluster_runs_a_two_seed_sweep_reported_as_a_local_one(tmp_path, ray_cluster):
    """hydra/launcher=ray_cluster joins a running cluster (address=auto, here through RAY_ADDRESS):
    the jobs run in the cluster's workers (their logs are in its session folder) and the sweep's
    folders and report are a local sweep's."""

    address, session = ray_cluster
    sweep = tmp_path / "sweep"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "seed=0,1", "hydra/launcher=ray_cluster"]
    cmd += [f"hydra.sweep.dir={sweep}", "collector.total_frames=32"]
    env = {**os.environ, "RAY_ADDRESS": address}
    result = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=900, env=env)
    assert result.returncode == 0, result.stderr[-3000:]
    jobs, summary = report(sweep)
    assert len(jobs) == 2 and (jobs.status == "complete").all()
    assert sorted(jobs.seed.tolist()) == ["0", "1"]
    assert int(summary["frames:count"].iloc[0]) == 2 and summary["frames:mean"].iloc[0] == 32
    worker_logs = "".join(p.read_text(errors="replace") for p in (session / "logs").glob("worker-*.out"))
    for folder in sorted(sweep.glob("*seed=*")):
        assert f"run folder: {folder}" in worker_logs  # trained by the cluster's workers


def test_the_optuna_presets_knobs_are_keys_of_the_hold_preset_inside_their_ranges():
    """conf/tune/*.yaml names its knobs as Optuna's strings; each must be a key its command accepts
    at both ends of its range (the hold preset's, or fishrl-design's for the design study;
    checked without the optional plugin installed)."""
    import re

    import yaml

    from fishrl.cli import load_config

    for preset in sorted((CONF / "tune").glob("*.yaml")):
        params = yaml.safe_load(preset.read_text())["hydra"]["sweeper"]["params"]
        assert len(params) >= 2, preset
        interval = re.compile(r"interval\(([^,]+),([^)]+)\)")
        ranges = {k: tuple(map(float, interval.search(v).groups())) for k, v in params.items()}
        app, base = ("design", []) if preset.stem == "design" else ("train", ["experiment=ablations/yaw_hold"])
        for end in (0, 1):  # every knob at its low end, then at its high end
            _, cfg = load_config(app, [*base, *(f"{k}={r[end]}" for k, r in ranges.items())])
            for key, r in ranges.items():
                node = cfg
                for part in key.split("."):
                    node = node[int(part)] if part.isdigit() else getattr(node, part)
                assert node == pytest.approx(r[end]), (preset.name, key)


@pytest.mark.slow
@pytest.mark.skipif(not _installed("hydra_plugins.hydra_optuna_sweeper"), reason="the optional [optuna] extra")
def test_optuna_preset_minimizes_what_the_training_jobs_return(tmp_path):
    import yaml

    sweep = tmp_path / "tune"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "+tune=yaw_hold", "hydra.sweeper.n_trials=2"]
    cmd += ["validation.interval_frames=48", "validation.duration_s=10", f"hydra.sweep.dir={sweep}"]
    result = _run(cmd, tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    trials = [json.loads(f.read_text())["validation_best"] for f in sorted(sweep.glob("*/final_metrics.json"))]
    assert len(trials) == 2
    best = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    assert best["best_value"] == pytest.approx(min(t["mean_abs_error_deg"] for t in trials))
    assert set(best["best_params"]) == {"agent.exploration.eps_end", "agent.lr_actor", "reward.Q.1"}


@pytest.mark.slow
def test_a_failing_job_does_not_stop_the_sweep_and_reruns_skip_finished_jobs(tmp_path):
    sweep = tmp_path / "sweep"
    cmd = [
        str(BIN / "fishrl-train"),
        "-m",
        "experiment=debug",
        "collector.total_frames=32",
        "fish.J_z=0.0035,-1.0",
        f"hydra.sweep.dir={sweep}",
    ]
    first = _run(cmd, tmp_path)
    assert first.returncode != 0, first.stderr[-3000:]  # the sweep ran both jobs, and says one failed
    jobs, _ = report(sweep)
    status = dict(zip(jobs["fish.J_z"], jobs.status))
    assert status == {"0.0035": "complete", "-1.0": "failed"}
    failed_dir = sweep / jobs.loc[jobs.status == "failed", "job"].iloc[0]
    assert "fish.J_z = -1.0 must be > 0" in (failed_dir / "error.txt").read_text()
    done_dir = sweep / jobs.loc[jobs.status == "complete", "job"].iloc[0]
    stamp = (done_dir / "final_metrics.json").stat().st_mtime
    second = _run(cmd, tmp_path)
    assert second.returncode != 0  # the failing job failed again
    assert (done_dir / "final_metrics.json").stat().st_mtime == stamp  # skipped, not rerun
    assert "skipping" in second.stderr + second.stdout
    # the same sweep with another seed: the seed is in the folder names, so its jobs get folders of
    # their own beside the first ones, which stay as they were
    third = _run([*cmd, "seed=7"], tmp_path)
    assert third.returncode != 0 and "skipping" not in third.stderr + third.stdout  # J_z = -1 fails again
    jobs, _ = report(sweep)
    assert sorted(jobs.job) == sorted(
        [*(p.name for p in (done_dir, failed_dir))] + [j for j in jobs.job if "seed=7" in j]
    )
    assert len(jobs) == 4 and sorted(jobs.status) == ["complete", "complete", "failed", "failed"]
    kept = json.loads((done_dir / "status.json").read_text())
    assert kept["status"] == "complete" and "seed=7" not in kept["overrides"]
    assert (done_dir / "final_metrics.json").stat().st_mtime == stamp


@pytest.mark.slow
def test_a_rerun_sweep_job_resumes_from_its_checkpoint_and_returns_the_sweep_objective(tmp_path):
    """In a multirun resume=auto is the default: a job that did not complete (killed, requeued)
    goes on from its checkpoint when the sweep runs again; status.json holds the objective the job
    returned (the best validation's average abs(theta_e))."""
    sweep = tmp_path / "sweep"
    cmd = [
        str(BIN / "fishrl-train"),
        "-m",
        "experiment=debug",
        "obs=state",
        "collector.total_frames=64",
        "validation.interval_frames=32",
        "validation.duration_s=10",
        f"hydra.sweep.dir={sweep}",
    ]
    assert _run(cmd, tmp_path).returncode == 0
    (job,) = [d for d in sweep.iterdir() if d.is_dir()]
    status = json.loads((job / "status.json").read_text())
    final = json.loads((job / "final_metrics.json").read_text())
    assert status["result"] == pytest.approx(final["validation_best"]["mean_abs_error_deg"])
    status["status"] = "running"  # as if it had been killed at its last checkpoint
    (job / "status.json").write_text(json.dumps(status))
    again = _run(cmd, tmp_path)
    assert again.returncode == 0
    assert "resumed from" in (job / "train.log").read_text()


@pytest.mark.slow
def test_reproduce_smoke_goes_from_training_to_figures_with_seeds_pooled(tmp_path):
    """make reproduce-smoke's pipeline: 2 configurations x 2 seeds trained and the pixel stage's one
    job, every policy evaluated, Figs 7-9 and paper_comparison.md with one column per configuration
    (n = 2, the pixel one n = 1) beside the baseline. The jobs run in the multirun's own process
    (Hydra's basic launcher, through the script's LAUNCHER): joblib's two workers would each import
    fishrl again (~7 s of CPU apiece), and joblib sweeps have their own tests."""
    result = _run_sweep_script(
        "reproduce.sh", "smoke", str(tmp_path / "r"), cwd=tmp_path, timeout=2700, LAUNCHER="hydra/launcher=basic"
    )
    assert result.returncode == 0, result.stderr[-3000:]
    md = (tmp_path / "r" / "figures" / "paper_comparison.md").read_text()
    assert "| quantity | paper | baseline | debug_hold_term | debug_paper_term | debug_pixels_paper_term |" in md
    assert md.count("(n = 2)") >= 10  # two columns pooled over 2 seeds (rows with no settled case show none)
    for stem in ("fig7_yaw_manoeuvre", "fig8_settling_time", "fig9_steady_state_error"):
        assert (tmp_path / "r" / "figures" / f"{stem}.png").exists()
    tables = sorted(p.name for p in (tmp_path / "r" / "figures" / "tables").glob("debug_*_seed*_yaw_grid.csv"))
    assert len(tables) == 5 and "debug_pixels_paper_term_seed0_yaw_grid.csv" in tables


AGENT_SEED_TINY = (
    "debug=default agent.compile=false validation.interval_frames=32 validation.step_deg=90 validation.offset_deg=45 "
    "distill.iterations=2 distill.frames_per_iteration=64 distill.updates_per_iteration=4 distill.batch_size=16 "
    "distill.dataset_size=1000 validation.duration_s=5 validation.waypoints_duration_s=5 validation.line_duration_s=5"
)


@pytest.mark.slow
def test_agent_seed_recipe_trains_both_teachers_then_their_student_and_goes_on_where_it_stopped(tmp_path):
    """sweeps/agent_seed.sh: a new seed of the one agent from nothing, the hold and go teachers of
    that seed, then the student named (here the pixel one) taught by exactly those two (its card
    names them); the same command again trains nothing, and with the student's folder gone trains
    the student alone, the state one when none is named."""
    out = tmp_path / "seed3"
    result = _run_sweep_script("agent_seed.sh", "3", str(out), "agent_pixels", cwd=tmp_path, OVERRIDES=AGENT_SEED_TINY)
    assert result.returncode == 0, result.stderr[-3000:]
    cards = {stage: json.loads((out / stage / "card.json").read_text()) for stage in ("hold", "go", "student")}
    assert all(card["seed"] == 3 for card in cards.values())
    presets = [cards[s]["experiment"] for s in ("hold", "go", "student")]
    assert presets == ["hold_fast", "ablations/agent_commanded", "agent_pixels"]
    student = cards["student"]
    assert student["obs"] == "pixels"
    assert student["hold_teacher"]["policy"] == str(out / "hold" / "checkpoints" / "policy_best.pt")
    assert student["teacher"]["policy"] == str(out / "go" / "checkpoints" / "policy_best.pt")
    kept = {stage: (out / stage / "checkpoints" / "policy_best.pt").stat().st_mtime_ns for stage in cards}

    again = _run_sweep_script("agent_seed.sh", "3", str(out), "agent_pixels", cwd=tmp_path, OVERRIDES=AGENT_SEED_TINY)
    assert again.returncode == 0, again.stderr[-3000:]
    assert (again.stdout + again.stderr).count("nothing to train") == 3
    assert {s: (out / s / "checkpoints" / "policy_best.pt").stat().st_mtime_ns for s in cards} == kept

    import shutil

    shutil.rmtree(out / "student")
    third = _run_sweep_script("agent_seed.sh", "3", str(out), cwd=tmp_path, OVERRIDES=AGENT_SEED_TINY)
    assert third.returncode == 0, third.stderr[-3000:]
    assert (third.stdout + third.stderr).count("nothing to train") == 2
    default = json.loads((out / "student" / "card.json").read_text())
    assert default["experiment"] == "ablations/agent_commanded_distilled" and default["obs"] == "state"


@pytest.mark.slow
def test_make_figures_stops_and_names_a_run_whose_evaluation_failed(tmp_path):
    """sweeps/figures.sh: a shipped run whose policy cannot be evaluated fails `make figures` with
    its name and the error, and the figures are not redrawn without it (fishrl-eval's multirun
    itself goes on past a failed job and exits 0)."""
    broken = tmp_path / "runs" / "broken_run"
    (broken / "checkpoints").mkdir(parents=True)
    (broken / "card.json").write_text("{}")
    (broken / "checkpoints" / "policy_best.pt").write_bytes(b"not a checkpoint")
    out = tmp_path / "figures"
    result = _run_sweep_script(
        "figures.sh", str(out), str(tmp_path / "runs"), "yaw_manoeuvre", cwd=tmp_path, FIGURE_JOBS="2"
    )
    assert result.returncode == 1, result.stderr[-3000:]
    assert "1 evaluation(s) failed" in result.stderr and "broken_run" in result.stderr
    assert "CheckpointError" in result.stderr  # the error itself, not only where to look
    assert not out.exists()  # nothing drawn from the evaluations that worked (the baseline's)
    assert list((tmp_path / "outputs" / "figures_eval_runs" / "baseline_yaw").glob("*/eval_meta.json"))


def test_failed_jobs_names_each_job_whose_status_says_failed_at_any_depth(tmp_path):
    """sweeps/failed_jobs.py, which figures.sh and reproduce.sh run before drawing: a job rerun to
    completion after a failure (its old error.txt still there) is not counted; a torn status is."""
    jobs = {"a/0": {"status": "complete"}, "a/1": {"status": "failed", "error": "CheckpointError: torn"}}
    for name, status in jobs.items():
        (tmp_path / name).mkdir(parents=True)
        (tmp_path / name / "status.json").write_text(json.dumps(status))
    (tmp_path / "a" / "0" / "error.txt").write_text("an old traceback")
    script = [sys.executable, str(ROOT / "sweeps" / "failed_jobs.py"), str(tmp_path)]
    result = subprocess.run(script, capture_output=True, text=True, check=False)
    assert result.returncode == 1 and result.stdout.splitlines() == [f"  {tmp_path / 'a' / '1'}: CheckpointError: torn"]
    (tmp_path / "a" / "1" / "status.json").write_text('{"status": "compl')
    result = subprocess.run(script, capture_output=True, text=True, check=False)
    assert result.returncode == 1 and "unreadable status.json" in result.stdout
    (tmp_path / "a" / "1" / "status.json").write_text('{"status": "complete"}')
    assert subprocess.run(script, capture_output=True, check=False).returncode == 0


def test_ship_run_never_replaces_a_shipped_run_silently(tmp_path):
    """sweeps/ship_run.sh: a second run shipped under a name already in docs/runs/ is refused (the
    shipped card and policy stay), REPLACE=1 replaces it, and a new name is shipped with rounds.csv."""
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    for name, text in {"card.json": '{"seed": 1}', "rounds.csv": "frames\n8\n", "checkpoints/policy.pt": "new"}.items():
        (run / name).write_text(text)
    shipped = tmp_path / "docs" / "runs" / "taken"
    (shipped / "checkpoints").mkdir(parents=True)
    (shipped / "card.json").write_text('{"seed": 0}')
    (shipped / "checkpoints" / "policy.pt").write_text("old")

    def ship(name: str, **env: str) -> subprocess.CompletedProcess:
        script = ["bash", str(ROOT / "sweeps" / "ship_run.sh"), str(run), name]
        return subprocess.run(
            script, cwd=tmp_path, capture_output=True, text=True, check=False, env={"PATH": "/usr/bin:/bin", **env}
        )

    refused = ship("taken")
    assert refused.returncode == 2 and "REPLACE=1" in refused.stderr
    assert (shipped / "card.json").read_text() == '{"seed": 0}' and (
        shipped / "checkpoints" / "policy.pt"
    ).read_text() == "old"
    assert ship("taken", REPLACE="1").returncode == 0 and (shipped / "checkpoints" / "policy.pt").read_text() == "new"
    assert ship("fresh").returncode == 0
    assert (tmp_path / "docs" / "runs" / "fresh" / "rounds.csv").read_text() == "frames\n8\n"
    assert ship("agent/nested").returncode == 0  # a name under docs/runs may have folders
    before = sorted(str(p) for p in tmp_path.rglob("*"))
    for outside in ("../../X", "/tmp/X", "a/../../../X", "./X"):  # never a path out of docs/runs
        escaped = ship(outside)
        assert escaped.returncode == 2 and "relative name under docs/runs" in escaped.stderr, outside
    assert sorted(str(p) for p in tmp_path.rglob("*")) == before and not Path("/tmp/X").exists()


@pytest.mark.slow
def test_score_rounds_scores_every_kept_round_as_fishrl_eval_and_the_validation_did(tmp_path, monkeypatch):
    """sweeps/score_rounds.py: one rounds.csv row per validated actor (validation.keep_each=true), in
    training order; its test grid is fishrl-eval's numbers for that actor, its validation grid the
    training's own validation of it."""
    import runpy

    from fishrl.agents import load_policy
    from fishrl.train import train

    run = tmp_path / "run"
    over = ["experiment=debug", "obs=state", "collector.total_frames=32", "validation.interval_frames=16"]
    train(compose_config("train", *over, "validation.duration_s=60", "validation.keep_each=true"), run)
    (run / ".hydra").mkdir()
    (run / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in [*over, "hydra.run.dir=x"]))
    script = runpy.run_path(str(ROOT / "sweeps" / "score_rounds.py"))
    monkeypatch.setitem(script["score_run"].__globals__, "GRIDS", {"test": (90.0, 0.0), "val": (10.0, 5.0)})
    rounds = script["score_run"](run).to_dict("records")
    kept = sorted((run / "checkpoints" / "validated").glob("policy_*.pt"))
    assert [r["frames"] for r in rounds] == [16, 32] and [r["round"] for r in rounds] == [1, 2]
    for row, policy in zip(rounds, kept, strict=True):
        cfg = compose_config("evaluate", f"policy={policy}", "eval=yaw_grid", "eval.step_deg=90")
        tested = run_eval(cfg, tmp_path / policy.stem)
        for grid, expected in (("test", yaw_grid_summary(tested)), ("val", load_policy(policy)[2]["validation"])):
            got = {k.removeprefix(f"{grid}/"): v for k, v in row.items() if k.startswith(f"{grid}/")}
            assert len(got) == 5 and got == pytest.approx({k: expected[k] for k in got}, nan_ok=True)
    # a second pass reuses the rows of unchanged policy files and scores only a changed one
    scored = []
    grid = script["score_run"].__globals__["yaw_grid"]
    monkeypatch.setitem(script["score_run"].__globals__, "yaw_grid", lambda *a, **k: scored.append(1) or grid(*a, **k))
    known = pd.DataFrame(rounds)
    assert script["score_run"](run, known).to_dict("records") == rounds and not scored
    torch.save(torch.load(kept[0], weights_only=False) | {"changed": 1}, kept[0])
    again = script["score_run"](run, known).to_dict("records")
    assert len(scored) == 2 and again[1] == rounds[1] and again[0]["sha1"] != rounds[0]["sha1"]
    # a grid's step changed under the same name rescores every round
    scored.clear()
    monkeypatch.setitem(script["score_run"].__globals__, "GRIDS", {"test": (120.0, 0.0), "val": (10.0, 5.0)})
    assert script["score_run"](run, pd.DataFrame(again))["grids"].tolist() == ["test:120+0 val:10+5"] * 2
    assert len(scored) == 2 * 2


def test_score_rounds_checks_every_run_folder_before_scoring_any(tmp_path):
    """A folder that is not a keep_each run stops the script naming it, before the good one before it
    is scored (no rounds.csv written)."""
    good, bad = tmp_path / "good", tmp_path / "bad"
    (good / ".hydra").mkdir(parents=True)
    (good / ".hydra" / "overrides.yaml").write_text("- experiment=debug\n")
    (good / "checkpoints" / "validated").mkdir(parents=True)
    (good / "checkpoints" / "validated" / "policy_000000000016.pt").write_bytes(b"")
    bad.mkdir()
    done = subprocess.run(
        [sys.executable, str(ROOT / "sweeps" / "score_rounds.py"), str(good), str(bad)], capture_output=True, text=True
    )
    assert done.returncode != 0 and f"{bad}: needs" in done.stderr and "keep_each=true" in done.stderr
    assert not (good / "rounds.csv").exists()


def test_hold_margin_passes_the_first_teacher_that_leaves_room_under_both_hold_targets(capsys):
    """sweeps/hold_margin.py on three shipped hold teachers of one seed, hold_fast's seed 3 and its
    retrains at 103 and 303: seed 3 is over both ceilings (33 of the 72 validation targets past
    10 deg, 5 beyond 4 deg) and passes only with both raised; 103 is over the second alone (10
    beyond 4 deg); 303 is within both, so `--first` names it; a missing path stops the script
    before any policy is scored."""
    import runpy

    main = runpy.run_path(str(ROOT / "sweeps" / "hold_margin.py"))["main"]
    runs = ROOT / "docs" / "runs" / "hold_fast"
    swings, loose, within = (str(runs / f"hold_fast_seed{s}" / "checkpoints" / "policy_best.pt") for s in (3, 103, 303))

    assert main([swings, loose, within]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert "past 10 deg at 33 " in lines[0] and "beyond 4 deg in the last 30 s at 5 " in lines[0]
    assert "past 10 deg at 7 " in lines[1] and "at 10 (ceiling 5%)" in lines[1]
    assert [line.rsplit(": ", 1)[1] for line in lines] == ["over", "over", "within"]
    assert main(["--first", swings, loose, within]) == 0 and capsys.readouterr().out.strip() == within
    assert main(["--first", swings, loose]) == 1 and not capsys.readouterr().out
    assert main(["--max-loose", "0.1", swings]) == 1 and main(["--max-swinging", "0.5", swings]) == 1
    assert main(["--max-swinging", "0.5", "--max-loose", "0.1", swings]) == 0
    assert main(["--max-loose", "0.2", loose]) == 0
    capsys.readouterr()
    with pytest.raises(SystemExit) as gone:
        main([within, "none.pt"])
    assert gone.value.code == 2 and "none.pt" in capsys.readouterr().err


def test_an_optional_plugin_whose_namespace_is_absent_counts_as_not_installed(monkeypatch):
    import importlib.util

    import test_sweeps

    def absent(name, *args):
        raise ModuleNotFoundError(f"No module named {name.split('.')[0]!r}")

    monkeypatch.setattr(importlib.util, "find_spec", absent)
    assert test_sweeps._installed("hydra_plugins.hydra_ray_launcher") is False
