"""tools/upgrade_runs.py: an earlier format's policy is refused with the command that upgrades it,
the upgrade keeps its weights and meta and fills its spec as the earlier fishrl read it, and a run
keeps one policy. The shipped runs are all upgraded."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import torch
from conftest import load_tool

from fishrl.agents.checkpoint import CheckpointError, load_policy, save_policy
from fishrl.agents.networks import make_actor, policy_spec_for
from fishrl.config import ActorConfig, ObsConfig, obs_of
from fishrl.envs.factory import make_env

ROOT = Path(__file__).resolve().parents[1]
TOOL = ROOT / "tools" / "upgrade_runs.py"


def write_v1(path: Path, obs: ObsConfig, drop: tuple[str, ...]) -> dict:
    """A policy as the earlier fishrl wrote it: format v1, its spec without the keys in `drop`."""
    spec = policy_spec_for(make_env(obs=obs, env={"num_envs": 2}), ActorConfig(hidden=[8], conv_channels=2))
    save_policy(path, make_actor(spec), spec, {"frames": 64})
    data = torch.load(path, weights_only=True)
    data["format"] = "fishrl-policy-v1"
    for key in drop:
        del data["spec"][key]
    torch.save(data, path)
    return data


def test_an_earlier_policy_is_refused_naming_the_upgrade_and_loads_the_same_after_it(tmp_path):
    run = tmp_path / "run" / "checkpoints"
    run.mkdir(parents=True)
    before = write_v1(
        run / "policy_best.pt", ObsConfig(mode="pixels", size=64, rho=2.5), ("head", "render", "speed_command")
    )
    write_v1(run / "policy.pt", obs_of("state"), ("speed_command",))
    with pytest.raises(CheckpointError, match=r"earlier fishrl \(fishrl-policy-v1.*tools/upgrade_runs.py"):
        load_policy(run / "policy_best.pt")
    rewritten, removed = load_tool("upgrade_runs").upgrade(tmp_path)
    assert [p.name for p in rewritten] == ["policy.pt", "policy_best.pt"] and removed == [run / "policy.pt"]
    assert not (run / "policy.pt").exists()  # the kept policy stays, the duplicate last one goes
    actor, spec, meta = load_policy(run / "policy_best.pt")
    assert meta == before["meta"] and spec.head == "deterministic" and spec.speed_command is None
    assert spec.render is not None and spec.render["rho"] == 5.0  # the defaults, which evaluation drew it with
    weights = actor.module.state_dict()
    assert all(torch.equal(weights[k], v) for k, v in before["state_dict"].items())
    assert load_tool("upgrade_runs").upgrade(tmp_path) == ([], [])  # once: nothing left to do


def test_every_shipped_run_is_in_todays_format_with_one_policy():
    done = subprocess.run(
        [sys.executable, str(TOOL), str(ROOT / "docs" / "runs"), "--check"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stdout + done.stderr
