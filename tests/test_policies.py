"""fishrl/eval/policies.py: which checkpoint a run folder means, and what a policy carries."""

from __future__ import annotations

from fishrl.agents.checkpoint import save_policy
from fishrl.agents.networks import make_actor, policy_spec_for
from fishrl.config import ActorConfig, obs_of
from fishrl.envs.factory import make_env
from fishrl.eval.policies import policy_from_checkpoint


def test_a_run_folder_means_its_kept_policy_and_its_last_where_none_was_kept(tmp_path):
    """`policy=<run folder>`: checkpoints/policy_best.pt (the validated one the figures draw);
    a run that validated nothing has only policy.pt, which it then means."""
    spec = policy_spec_for(make_env(obs=obs_of("state"), env={"num_envs": 2}), ActorConfig(hidden=[8]))
    (tmp_path / "checkpoints").mkdir()
    save_policy(tmp_path / "checkpoints" / "policy.pt", make_actor(spec), spec, {"frames": 200})
    assert policy_from_checkpoint(tmp_path)[0].path == tmp_path / "checkpoints" / "policy.pt"
    save_policy(tmp_path / "checkpoints" / "policy_best.pt", make_actor(spec), spec, {"frames": 100})
    assert policy_from_checkpoint(tmp_path)[0].path == tmp_path / "checkpoints" / "policy_best.pt"
