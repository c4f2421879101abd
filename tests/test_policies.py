"""fishrl/eval/policies.py: which checkpoint a run folder means, and what a policy carries."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import torch
from conftest import compose_config

from fishrl.agents import CheckpointError, load_policy
from fishrl.agents.checkpoint import save_policy
from fishrl.agents.networks import make_actor, policy_spec_for
from fishrl.config import ActorConfig, obs_of
from fishrl.envs.factory import make_env
from fishrl.errors import ConfigError
from fishrl.eval.policies import policy_from_checkpoint
from fishrl.eval_cli import run_eval
from fishrl.train import train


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


def test_checkpoints_cannot_execute_code(tmp_path):
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    path = tmp_path / "policy.pt"
    torch.save({"format": "fishrl-policy-v2", "spec": Evil()}, path)
    with pytest.raises(CheckpointError, match="corrupt or partial"):
        load_policy(path)
    assert not marker.exists()


@pytest.mark.slow
def test_a_policy_for_another_observation_is_refused(tmp_path):
    train(compose_config("train", "experiment=debug", "collector.total_frames=32"), tmp_path)
    policy = tmp_path / "checkpoints" / "policy.pt"
    with pytest.raises(ConfigError, match="trained with obs=pixels"):
        run_eval(compose_config("evaluate", f"policy={policy}", "obs_mode=state"), tmp_path / "eval")


def test_a_random_bytes_checkpoint_is_refused_without_torchs_unsafe_advice(tmp_path):
    path = tmp_path / "policy.pt"
    path.write_bytes(os.urandom(256))
    with pytest.raises(CheckpointError) as info:
        load_policy(path)
    assert "corrupt or partial" in str(info.value) and "weights_only=False" not in str(info.value)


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
