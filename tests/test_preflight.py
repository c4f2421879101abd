"""fishrl.run.preflight: a resume that cannot go on is refused before the run folder is touched."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import forkcli
import pandas as pd
import pytest
import torch
from conftest import compose_config as compose_cfg

from fishrl.agents.checkpoint import CheckpointError
from fishrl.run.preflight import check_train
from fishrl.train import train

BIN = Path(sys.executable).parent
DEBUG = ("experiment=debug", "obs=state", "collector.total_frames=64", "checkpoint.interval_frames=32")


def _files(run: Path) -> dict[str, bytes]:
    """Every file of a run folder and its bytes, but the lock (its holder's pid) and Hydra's log."""
    return {
        str(p.relative_to(run)): p.read_bytes()
        for p in sorted(run.rglob("*"))
        if p.is_file() and p.name not in (".lock", "train.log")
    }


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A finished debug run made by the CLI (its .hydra files, status, card and checkpoints)."""
    run = tmp_path_factory.mktemp("finished") / "run"
    cmd = [str(BIN / "fishrl-train"), *DEBUG, f"hydra.run.dir={run}"]
    result = forkcli.run(cmd, capture_output=True, text=True, timeout=900, cwd=run.parent)
    assert result.returncode == 0, result.stderr[-2000:]
    return run


@pytest.mark.slow
@pytest.mark.parametrize(
    "change, said",
    [
        ("agent=td3", "another model/obs config"),
        ("agent.actor.hidden=[16,16]", "another model/obs config"),
        ("fish.J_z=0.02", "fish.J_z"),
        ("reward=paper_text", "reward."),
        ("task.terminate_on_target=false", "task.terminate_on_target"),
    ],
)
def test_a_refused_resume_leaves_the_run_byte_for_byte_and_its_own_command_still_works(finished, change, said):
    before = _files(finished)
    cmd = [str(BIN / "fishrl-train"), *DEBUG, change, f"resume={finished}"]
    refused = forkcli.run(cmd, capture_output=True, text=True, timeout=900, cwd=finished.parent)
    out = refused.stdout + refused.stderr
    assert refused.returncode != 0 and said in out and "Nothing was changed" in out, out[-2000:]
    assert _files(finished) == before  # config.yaml, command.txt, .hydra/, status.json, card: untouched
    # the run's own command is still its own: it resumes (complete: nothing to train), not "another run"
    own = [str(BIN / "fishrl-train"), *DEBUG, f"resume={finished}"]
    again = forkcli.run(own, capture_output=True, text=True, timeout=900, cwd=finished.parent)
    assert again.returncode == 0 and "nothing to train" in again.stdout + again.stderr, again.stderr[-2000:]
    assert json.loads((finished / "status.json").read_text())["status"] == "complete"


@pytest.mark.slow
def test_a_run_whose_every_checkpoint_is_torn_is_refused_and_its_log_kept(tmp_path):
    train(compose_cfg("train", *DEBUG), tmp_path)
    rows = len(pd.read_csv(tmp_path / "metrics.csv"))
    ckpt = tmp_path / "checkpoints"
    for name in ("training_state.pt", "training_state.prev.pt"):
        (ckpt / name).write_bytes((ckpt / name).read_bytes()[:500])
    with pytest.raises(CheckpointError, match=r"no readable training state in .*checkpoints.*Nothing was changed"):
        train(compose_cfg("train", *DEBUG, "collector.total_frames=96", "resume=auto"), tmp_path)
    assert len(pd.read_csv(tmp_path / "metrics.csv")) == rows > 0  # never restarted in place


def test_no_checkpoint_at_all_is_a_fresh_start_and_a_missing_path_is_refused(tmp_path):
    check_train(compose_cfg("train", *DEBUG, "resume=auto"), tmp_path)  # nothing there yet: nothing to refuse
    with pytest.raises(CheckpointError, match="no training_state.pt at /nonexistent"):
        check_train(compose_cfg("train", *DEBUG, "resume=/nonexistent"), tmp_path)


@pytest.mark.slow
def test_a_checkpoint_records_its_problem_and_one_without_the_record_is_refused_before_the_folder(tmp_path):
    train(compose_cfg("train", *DEBUG), tmp_path)
    path = tmp_path / "checkpoints" / "training_state.pt"
    state = torch.load(path, weights_only=True)
    assert state["problem"]["fish"]["J_z"] > 0 and state["problem"]["reward"]["Q"]
    del state["problem"]
    torch.save(state, path)
    before = {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.is_file()}
    with pytest.raises(CheckpointError, match="holds no record of the problem"):
        check_train(compose_cfg("train", *DEBUG, "resume=auto"), tmp_path)  # not resumed unchecked
    assert {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.is_file()} == before


@pytest.mark.slow
@pytest.mark.skipif(not importlib.util.find_spec("hydra_plugins.hydra_optuna_sweeper"), reason="the [optuna] extra")
def test_an_optuna_sweep_with_validation_off_is_refused_before_any_trial_trains(tmp_path):
    sweep = tmp_path / "tune"
    cmd = [str(BIN / "fishrl-train"), "-m", "experiment=debug", "+tune=yaw_hold", "hydra.sweeper.n_trials=2"]
    result = forkcli.run([*cmd, f"hydra.sweep.dir={sweep}"], capture_output=True, text=True, timeout=900, cwd=tmp_path)
    out = result.stdout + result.stderr
    assert result.returncode != 0 and "validation.interval_frames = 0 validates nothing" in out, out[-3000:]
    assert "objective function returned nan" not in out and not list(sweep.glob("*/metrics.csv"))


def test_a_resume_path_that_does_not_exist_is_refused_before_hydra_makes_a_folder(tmp_path, capsys, monkeypatch):
    from fishrl.cli import resume_in_place

    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        resume_in_place(["experiment=debug", "resume=/nonexistent"])
    assert stop.value.code == 2 and "resume = '/nonexistent' does not exist" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [] and resume_in_place(["resume=auto"]) == ["resume=auto"]


def test_a_teacher_that_is_not_a_policy_is_refused_before_hydra_makes_a_folder(tmp_path, capsys):
    """distill.teacher=/etc/passwd passed the check that the file exists, failed after the run folder
    was made, and its message advised deleting the file."""
    from fishrl.cli import check_before_run

    not_a_policy = tmp_path / "passwd"
    not_a_policy.write_text("root:x:0:0:root:/root:/bin/bash\n")
    run = tmp_path / "run"
    with pytest.raises(SystemExit) as stop:
        check_before_run(
            "train", ["experiment=hold_pixels_distilled", f"distill.teacher={not_a_policy}", f"hydra.run.dir={run}"]
        )
    err = capsys.readouterr().err
    assert stop.value.code == 2 and f"distill.teacher = '{not_a_policy}'" in err and "not a checkpoint" in err
    assert "Delete" not in err and not run.exists() and not_a_policy.exists()


@pytest.mark.parametrize(
    ("overrides", "refused"),
    [
        (["eval=yaw_grid"], False),
        (["eval=yaw_grid", "eval.step_deg=0.1", "eval.duration_s=86400"], True),  # 3,600 fish for a day
        (["eval=robustness", "eval.step_deg=1", "eval.duration_s=86400"], True),  # 5,400 fish for a day
        (["eval=line", "eval.duration_s=86400"], False),  # 5 fish
    ],
)
def test_an_evaluation_whose_records_exceed_the_memory_is_refused_before_hydra_makes_a_folder(
    tmp_path, capsys, overrides, refused
):
    from fishrl.cli import check_before_run

    run = tmp_path / "eval"
    if not refused:
        check_before_run("evaluate", [*overrides, f"hydra.run.dir={run}"])
        return
    with pytest.raises(SystemExit) as stop:
        check_before_run("evaluate", [*overrides, f"hydra.run.dir={run}"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "GiB of RAM" in err and "eval.duration_s or the suite's cases" in err
    assert not run.exists()


@pytest.mark.parametrize("suite", ["yaw_grid", "yaw_manoeuvre", "waypoints", "line", "robustness"])
def test_a_suites_case_count_is_the_batch_it_swims(suite, monkeypatch):
    """The memory estimate counts the fish each suite rolls at once: the same number the suite asks
    of the env (recorded here instead of swimming)."""
    import fishrl.eval.suites as suites
    from fishrl.config import typed
    from fishrl.eval.policies import baseline_policy

    cfg = typed(compose_cfg("evaluate", f"eval={suite}", "eval.duration_s=1"), "evaluate")
    asked = []

    def rollout(policy, obs_mode, fish, sim, task, n, duration_s):
        asked.append(n)
        raise RuntimeError("counted")

    monkeypatch.setattr(suites, "suite_rollout", rollout)
    with pytest.raises(RuntimeError, match="counted"):
        suites.SUITES.lookup(suite).run(baseline_policy(), fish=cfg.fish, sim=cfg.sim, **cfg.eval.kwargs())
    assert asked == [cfg.eval.cases()]


def test_a_slurm_job_given_less_memory_than_its_estimate_is_refused_naming_cluster_mem_gb(monkeypatch):
    """Inside a SLURM job (SLURM_MEM_PER_NODE, its --mem in MB) the estimate is held to the job's
    memory as well as the machine's, before the run folder is touched."""
    from fishrl.cli import load_config
    from fishrl.errors import ConfigError
    from fishrl.run.preflight import check_machine, train_memory_bytes

    _, cfg = load_config("train", ["experiment=hold_pixels"])
    need_mb = sum(train_memory_bytes(cfg).values()) / 2**20
    monkeypatch.setenv("SLURM_MEM_PER_NODE", str(int(need_mb * 0.9)))
    with pytest.raises(ConfigError, match=r"SLURM job's memory \(--mem=\d+M; raise cluster.mem_gb\)"):
        check_machine(cfg)
    _, small = load_config("train", ["experiment=hold"])
    check_machine(small)  # a state run fits
    monkeypatch.setenv("SLURM_MEM_PER_NODE", str(int(need_mb * 1.1)))
    check_machine(cfg)  # enough --mem (and these 24 GiB machines hold its ~13 GiB)


def test_every_presets_cluster_memory_holds_its_preflight_estimate():
    """cluster.mem_gb, what hydra/launcher=slurm asks for, is set from the preflight's estimate:
    each preset's is at least its estimate plus 1 GiB for Python, torch and the libraries."""
    from fishrl.cli import load_config
    from fishrl.run.preflight import train_memory_bytes

    conf = Path(__file__).resolve().parents[1] / "conf" / "experiment"
    for preset in sorted(conf.rglob("*.yaml")):
        name = preset.relative_to(conf).with_suffix("").as_posix()
        _, cfg = load_config("train", [f"experiment={name}"])
        need = sum(train_memory_bytes(cfg).values()) + 2**30
        assert cfg.cluster.mem_gb * 2**30 >= need, (name, cfg.cluster.mem_gb, need / 2**30)
