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


def test_a_camera_policy_records_its_camera_and_is_shown_the_frames_it_was_trained_on(tmp_path):
    """obs=camera: a two-channel CNN; the checkpoint records the camera's settings, evaluation's env
    draws the same frames, and an env whose camera is north-up is refused for an ego-trained policy."""
    import dataclasses

    import pytest
    import torch

    from fishrl.agents.checkpoint import CheckpointError, check_policy_fits
    from fishrl.config import CameraConfig, ObsConfig
    from fishrl.eval.suites import observation_for

    trained = ObsConfig(mode="camera", size=64, rho=2.5, camera=CameraConfig(rho=2.0, trail_steps=4))
    train_env = make_env(obs=trained)
    spec = policy_spec_for(train_env, ActorConfig())
    path = save_policy(tmp_path / "policy.pt", make_actor(spec), spec)
    policy, obs_mode = policy_from_checkpoint(path)
    assert obs_mode == "camera" and policy.spec.render["camera"] == dataclasses.asdict(trained.camera)
    assert policy.actor.module.cnn[0].in_channels == 2
    eval_env = make_env(obs=observation_for(policy, obs_mode))
    first = train_env.reset()
    assert torch.equal(eval_env.reset()["pixels"], first["pixels"])
    assert policy(first).shape == (1, 2)
    world = dataclasses.replace(trained, camera=CameraConfig(frame="world", rho=2.0, trail_steps=4))
    with pytest.raises(CheckpointError, match=r"obs.camera=.*'ego'.* but this env draws obs.camera=.*'world'"):
        check_policy_fits(policy.spec, make_env(obs=world))
