"""Env contracts: TorchRL specs, gymnasium's checker, determinism, partial resets, memory, faults."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from torchrl.envs.utils import check_env_specs

import fishrl.envs
from fishrl.config import RewardConfig
from fishrl.envs.factory import make_core, make_env
from fishrl.reward import TERMS

TASKS = ["yaw", "waypoints", "line"]
OBS = ["pixels", "state", "camera"]
VECTOR = {"pixels": 7, "state": 11, "camera": 3}


@pytest.mark.parametrize("obs", OBS)
@pytest.mark.parametrize("task", TASKS)
def test_check_env_specs(task, obs):
    env = make_env(task={"name": task}, obs={"mode": obs}, env={"num_envs": 3})
    check_env_specs(env, seed=0)
    td = env.rollout(5, break_when_any_done=False)
    assert td["next", "observation"].shape == (3, 5, VECTOR[obs])
    assert ("pixels" in td.keys()) == (obs != "state")


@pytest.mark.parametrize("obs", OBS)
@pytest.mark.parametrize("env_id", sorted(fishrl.envs.ENV_IDS))
def test_gymnasium_check_env(env_id, obs):
    env = gym.make(env_id, obs=obs, render_mode="rgb_array")
    check_env(env.unwrapped)
    assert env.spec.max_episode_steps is None  # the env truncates at its own t_total


def test_gymnasium_obs_may_carry_the_muscle_temperatures_and_unknown_obs_is_refused():
    env, plain = (gym.make("fishrl/FishYaw-v0", obs=o) for o in ("state+temperatures", "state"))
    check_env(env.unwrapped)
    (obs, _), (state, _) = env.reset(seed=0), plain.reset(seed=0)
    assert obs.shape == (15,) and np.all(obs[-4:] == 0.0)  # at ambient temperature
    for _ in range(4):  # u1 < 0 heats m1, u2 > 0 heats m4: only their temperatures rise
        (obs, *_), (state, *_) = (e.step(np.array([-20.0, 20.0], dtype=np.float32)) for e in (env, plain))
    np.testing.assert_array_equal(obs[:11], state)  # obs=state's vector, then the temperatures
    assert obs[11] > 0.5 and obs[14] > 0.5 and obs[12] == obs[13] == 0.0
    pixels = gym.make("fishrl/FishYaw-v0", obs="pixels+temperatures")
    assert pixels.observation_space["vector"].shape == (11,)
    with pytest.raises(ValueError, match="obs = 'temps' is unknown; choose pixels, state or camera"):
        gym.make("fishrl/FishYaw-v0", obs="temps")


@pytest.mark.parametrize("t_total", [20.0, 400.0])
def test_gymnasium_episode_length_follows_t_total(t_total):
    env = gym.make("fishrl/FishYaw-v0", obs="state", t_total=t_total, task={"terminate_on_target": False})
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        _, _, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
        assert not terminated
        steps += 1
    assert steps == int(t_total / 0.5)


def test_gymnasium_task_kwarg_overrides_the_task_group():
    """The documented call: `task={...}` holds conf/task/<task>.yaml's keys; a bad one is named."""
    env = gym.make("fishrl/FishWaypoints-v0", obs="state", task={"radius": 2.5, "init_pose": [3.0, 4.0, 90.0]})
    _, info = env.reset(seed=0)
    assert env.unwrapped.core.task.cfg.radius == 2.5
    assert (info["x"], info["y"], info["theta"]) == pytest.approx((3.0, 4.0, np.pi / 2), abs=1e-6)
    from fishrl.errors import ConfigError

    with pytest.raises(ConfigError, match="unknown key 'task.radus'. Did you mean 'radius'"):
        gym.make("fishrl/FishWaypoints-v0", task={"radus": 2.5})


def test_gymnasium_reset_options_are_honoured_and_unknown_ones_refused():
    yaw = gym.make("fishrl/FishYaw-v0", obs="state")
    _, info = yaw.reset(seed=0, options={"theta": 1.0, "theta_star": -0.5})
    assert info["theta"] == pytest.approx(1.0, abs=1e-6) and info["theta_target"] == pytest.approx(-0.5, abs=1e-6)
    assert info["theta_error"] == pytest.approx(-1.5, abs=1e-6)
    _, again = yaw.reset(seed=0)  # options hold for that reset only
    assert again["theta_target"] == 0.0 and again["theta"] != pytest.approx(1.0, abs=1e-6)
    line = gym.make("fishrl/FishLine-v0", obs="state")
    _, info = line.reset(options={"pose": [2.0, -7.0, 0.25]})
    assert (info["x"], info["y"], info["theta"], info["cte"]) == pytest.approx((2.0, -7.0, 0.25, -7.0), abs=1e-6)
    with pytest.raises(ValueError, match=r"reset options \['speed'\] are unknown for task 'yaw'; known: \['theta'"):
        yaw.reset(options={"speed": 1.0})


def test_gymnasium_reset_poses_are_wrapped_and_bounded_so_the_first_step_is_finite():
    """theta = 1e300 rad gave a NaN observation and a physics fault on the first step."""
    yaw = gym.make("fishrl/FishYaw-v0", obs="state")
    obs, info = yaw.reset(seed=0, options={"theta": 1e300, "theta_star": -1e300})
    assert np.isfinite(obs).all() and -np.pi <= info["theta"] <= np.pi
    obs, *_, info = yaw.step(np.zeros(2, dtype=np.float32))
    assert np.isfinite(obs).all() and not info["physics_fault"]
    assert yaw.reset(options={"theta": 2 * np.pi + 1.0})[1]["theta"] == pytest.approx(1.0, abs=1e-6)  # a heading
    for bad in ({"theta": float("inf")}, {"theta_star": float("nan")}):
        with pytest.raises(ValueError, match="must be a finite angle in radians"):
            yaw.reset(options=bad)
    line = gym.make("fishrl/FishLine-v0", obs="state")
    with pytest.raises(ValueError, match=r"x and y must be finite cm within \+-100000"):
        line.reset(options={"pose": [1e300, 0.0, 0.0]})


@pytest.mark.parametrize("obs", OBS)
def test_gymnasium_render_is_a_colour_world_view_beside_the_observation(obs):
    env = gym.make("fishrl/FishWaypoints-v0", obs=obs, render_mode="rgb_array")
    env.reset(seed=0, options={"pose": [4.0, 2.0, 0.5]})
    for k in range(6):
        env.step(np.array([0.0, 20.0 if k % 2 else -20.0], dtype=np.float32))
    frame = env.render()
    assert frame.shape == (256, 512, 3) and frame.dtype == np.uint8
    world, image = frame[:, :256], frame[:, 256:]
    assert (world[..., 1].astype(int) - world[..., 0]).max() > 100  # green: waypoints and the target arrow
    assert (world[..., 0].astype(int) - world[..., 2]).max() > 100  # red: the head
    assert (image[..., 0] == image[..., 1]).all() and (image > 200).any()  # the grey observation, with a body
    plain = gym.make("fishrl/FishYaw-v0", obs=obs)
    plain.reset(seed=0)
    assert plain.render() is None  # no render_mode, no frame


def test_gymnasium_vector_env_matches_gymnasiums_sync_vector_env_step_for_step():
    """make_vec(..., "vector_entry_point") serves N fish from one batched core, with the same
    observations, rewards, flags and next-step autoresets as gymnasium's SyncVectorEnv of N single envs."""
    kwargs = {"obs": "state", "t_total": 6.0, "task": {"init_theta_deg": [30.0], "threshold_deg": 25.0}}
    ours = gym.make_vec("fishrl/FishYaw-v0", num_envs=3, vectorization_mode="vector_entry_point", **kwargs)
    theirs = gym.make_vec("fishrl/FishYaw-v0", num_envs=3, vectorization_mode="sync", **kwargs)
    assert type(ours).__name__ == "FishVectorEnv" and ours.metadata["autoreset_mode"].name == "NEXT_STEP"
    assert ours.single_observation_space == theirs.single_observation_space
    a, _ = ours.reset(seed=0)
    b, _ = theirs.reset(seed=0)
    np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(30):
        act = rng.uniform(-25, 25, size=(3, 2)).astype(np.float32)
        oa, ra, ta, tra, ia = ours.step(act)
        ob, rb, tb, trb, ib = theirs.step(act)
        np.testing.assert_allclose(oa, ob, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(ra, rb, rtol=1e-6, atol=1e-12)
        np.testing.assert_array_equal(ta, tb)
        np.testing.assert_array_equal(tra, trb)
        np.testing.assert_allclose(ia["theta_error"], ib["theta_error"], atol=1e-6)
        assert ours.observation_space.contains(oa)
        ended += int((ta | tra).sum())
    assert ended >= 3  # episodes ended (by target and by time) and were autoreset on the way


def test_a_seeded_vector_env_starts_fish_i_as_the_single_env_seeded_seed_plus_i():
    """gymnasium's convention (SyncVectorEnv seeds sub-env i with seed + i): random start headings,
    and through the autoresets each fish draws on from its own stream."""
    kwargs = {"obs": "state", "t_total": 3.0}
    ours = gym.make_vec("fishrl/FishYaw-v0", num_envs=3, vectorization_mode="vector_entry_point", **kwargs)
    theirs = gym.make_vec("fishrl/FishYaw-v0", num_envs=3, vectorization_mode="sync", **kwargs)
    a, _ = ours.reset(seed=5)
    b, _ = theirs.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    single, _ = gym.make("fishrl/FishYaw-v0", **kwargs).reset(seed=7)
    np.testing.assert_array_equal(a[2], single)
    starts = 0
    for _ in range(20):  # 6 steps an episode: three autoresets per fish
        act = np.zeros((3, 2), dtype=np.float32)
        oa, _, ta, tra, _ = ours.step(act)
        ob, _, tb, trb, _ = theirs.step(act)
        np.testing.assert_allclose(oa, ob, rtol=1e-6, atol=1e-6)
        starts += int((ta | tra).sum())
    assert starts >= 6 and len({float(x) for x in a[:, 0]}) == 3  # fresh headings, distinct per fish


def test_reward_terms_sum_to_the_reward():
    env = make_env(task={"name": "yaw", "terminate_on_target": False}, env={"num_envs": 4})
    td = env.rollout(20, break_when_any_done=False)
    nxt = td["next"]
    total = sum(nxt["info", f"reward_{t}"].double() for t in TERMS)
    torch.testing.assert_close(total, nxt["reward"].squeeze(-1).double(), rtol=1e-5, atol=1e-12)
    assert (nxt["reward"] < 0).all()


def test_the_env_pays_the_hold_bonus_by_each_fishs_commanded_speed():
    """reward.hold_bonus_max_speed = 0 with a speed command: the bonus in the hold fish's reward
    (v* = 0) and not in the go fish's, read from the task's v* each step."""
    commanded = {
        "name": "yaw",
        "terminate_on_target": False,
        "terminate_on_speed": False,
        "speed_command": {"enabled": True},
    }
    band = {"hold_bonus": 6.0, "hold_deg": 180.0}  # every heading is inside: the bonus is all the difference

    def heading_terms(**reward):
        core = make_core(task=commanded, reward=reward, obs={"mode": "state"}, env={"num_envs": 16})
        core.seed(3)
        core.reset()
        info = core.step(torch.zeros(16, 2))["info"]
        return info["reward_heading"].double(), core.task.speed_target.clone()

    plain, v_star = heading_terms()
    hold_only, _ = heading_terms(**band, hold_bonus_max_speed=0.0)
    everywhere, _ = heading_terms(**band)
    assert 0 < int((v_star == 0).sum()) < 16  # both kinds of episode in the batch
    eta = RewardConfig().eta
    torch.testing.assert_close(hold_only - plain, 6.0 * eta * (v_star == 0).double(), rtol=1e-4, atol=1e-12)
    torch.testing.assert_close(
        everywhere - plain, torch.full((16,), 6.0 * eta, dtype=torch.float64), rtol=1e-4, atol=1e-12
    )


def test_same_seed_same_trajectory_different_seed_different():
    def rollout(seed):
        env = make_env(obs={"mode": "state"}, env={"num_envs": 3})
        env.set_seed(seed)
        torch.manual_seed(seed)
        return env.rollout(10, break_when_any_done=False)

    a, b, c = rollout(1), rollout(1), rollout(2)
    assert torch.equal(a["observation"], b["observation"]) and torch.equal(a["next", "reward"], b["next", "reward"])
    assert not torch.equal(a["observation"][:, 0], c["observation"][:, 0])


def test_partial_reset_leaves_the_other_fish_untouched():
    env = make_env(task={"name": "yaw", "terminate_on_target": False}, env={"num_envs": 3})
    td = env.reset()
    for _ in range(4):
        td["action"] = torch.full((3, 2), 20.0)
        td = env.step(td)["next"].clone()
    before = env.core.state.clone()
    mask = torch.tensor([[False], [True], [False]])
    td["_reset"] = mask  # TorchRL's partial-reset protocol: the other fish keep td's entries
    out = env.reset(td.clone())
    after = env.core.state
    assert torch.equal(after[[0, 2]], before[[0, 2]])
    assert after[1, 3:].abs().max() == 0  # fish 1 back at rest
    assert torch.equal(out["observation"][[0, 2]], td["observation"][[0, 2]])
    assert torch.equal(out["pixels"][[0, 2]], td["pixels"][[0, 2]])
    assert env.core.steps.tolist() == [4, 0, 4]


def test_observations_do_not_share_memory():
    env = make_env(env={"num_envs": 2})
    td0 = env.reset()
    td0["action"] = torch.full((2, 2), 25.0)
    td1 = env.step(td0.clone())["next"]
    assert td1["pixels"].data_ptr() != td0["pixels"].data_ptr()
    snapshot = td1["pixels"].clone()
    td1["action"] = torch.full((2, 2), -25.0)
    env.step(td1.clone())
    assert torch.equal(td1["pixels"], snapshot)  # stepping again does not overwrite old observations
    gym_env = gym.make("fishrl/FishYaw-v0")
    o0, _ = gym_env.reset(seed=0)
    o1, *_ = gym_env.step(np.array([0.0, 25.0], dtype=np.float32))
    assert not np.shares_memory(o0["image"], o1["image"])
    assert not np.array_equal(o0["image"], o1["image"])


def test_no_constant_observation_entries_except_targets():
    env = make_env(task={"name": "yaw", "terminate_on_target": False}, obs={"mode": "state"}, env={"num_envs": 8})
    env.set_seed(0)
    td = env.rollout(30, break_when_any_done=False)
    std = td["next", "observation"].reshape(-1, 11).std(0)
    assert (std[[0, 1, 2, 3, 7, 8, 9, 10]] > 0).all()
    assert (std[4:7] == 0).all()  # the targets omega*, v*, alpha*


@pytest.mark.parametrize("mode", OBS)
def test_obs_temperatures_appends_the_four_muscle_temperatures_in_units_of_50_degc(mode):
    from fishrl.physics.state import TEMPERATURES

    kw = dict(obs={"mode": mode}, env={"num_envs": 3})
    plain, hot = make_core(**kw), make_core(**{**kw, "obs": {"mode": mode, "temperatures": True}})
    for core in (plain, hot):
        for _ in range(4):  # heat the muscles (each input drives one muscle of its pair)
            obs = core.step(torch.tensor([[25.0, 25.0], [-25.0, 10.0], [5.0, -25.0]]))
    assert hot.vector_dim == plain.vector_dim + 4 and hot.obs_cfg.vector_fields[-4:] == ("dT1", "dT2", "dT3", "dT4")
    vector = obs["observation"]
    assert torch.equal(vector[:, : plain.vector_dim], plain.observe()["observation"])  # the rest unchanged
    temps = hot.state[:, TEMPERATURES].float()
    assert temps.max() > 1.0  # the muscles did heat
    torch.testing.assert_close(vector[:, -4:], temps / 50.0)


def test_obs_camera_sees_the_body_image_and_the_camera_and_of_the_vector_only_the_command():
    """obs=camera: channel 0 is obs=pixels' image, channel 1 the camera frame overlaid with the one
    before (a turning fish leaves its previous ray at level 128); the vector is omega*, v*, alpha*."""
    kw = dict(env={"num_envs": 2}, task={"name": "yaw", "terminate_on_target": False})
    camera, pixels = make_core(obs={"mode": "camera"}, **kw), make_core(obs={"mode": "pixels"}, **kw)
    for core in (camera, pixels):
        core.reset()
        for _ in range(6):
            core.step(torch.tensor([[25.0, 25.0], [-25.0, 0.0]]))
    out, plain = camera.observe(), pixels.observe()
    seen = out["pixels"]
    assert seen.shape == (2, 2, 128, 128)
    assert camera.obs_cfg.vector_fields == ("omega_target", "speed_target", "alpha_target")
    assert torch.equal(seen[:, :1], plain["pixels"])
    torch.testing.assert_close(out["observation"], plain["observation"][:, 4:7])
    assert set(seen[:, 1].unique().tolist()) == {0, 128, 255}
    assert not torch.equal(seen[:, 1], seen[:, 0])  # another picture than the body image
    space = gym.make("fishrl/FishYaw-v0", obs="camera").observation_space
    assert space["image"].shape == (2, 128, 128) and space["vector"].shape == (3,)


def test_obs_camera_overlays_the_frame_lag_steps_before():
    """obs.camera.lag_steps=3: level 128 is where the fish's camera frame of three steps before was
    and its current one is not (the current frames are lag 1's: the same fish, the same actions)."""
    kw = dict(env={"num_envs": 2}, task={"name": "yaw", "terminate_on_target": False})
    one, three = (make_core(obs={"mode": "camera", "camera": {"lag_steps": k}}, **kw) for k in (1, 3))
    current, lagged = [], []
    for core, seen in ((one, current), (three, lagged)):
        core.reset()
        for _ in range(7):
            seen.append(core.step(torch.tensor([[25.0, 25.0], [-25.0, 5.0]]))["pixels"][:, 1])
    for n in range(3, 7):
        assert torch.equal(lagged[n] == 255, current[n] == 255)
        assert torch.equal(lagged[n] == 128, (current[n - 3] == 255) & (current[n] != 255))
    assert not torch.equal(lagged[6] == 128, current[6] == 128)


def test_pixel_observation_shows_the_previous_body():
    env = make_env(env={"num_envs": 1}, task={"name": "yaw", "terminate_on_target": False})
    td = env.reset()
    assert set(td["pixels"].unique().tolist()) == {0, 255}  # after reset: no previous body
    td["action"] = torch.tensor([[0.0, 25.0]])
    nxt = env.step(td)["next"]
    assert set(nxt["pixels"].unique().tolist()) == {0, 128, 255}


def test_physics_fault_fails_the_episode_not_the_learner():
    env = make_env(
        fish={"J_z": 1e-30, "K_M": 0.0},
        task={"name": "yaw", "terminate_on_target": False},
        obs={"mode": "state"},
        env={"num_envs": 2},
    )
    td = env.reset()
    faults = []
    for _ in range(10):
        td["action"] = torch.tensor([[0.0, 25.0], [0.0, -25.0]])
        nxt = env.step(td)["next"]
        assert torch.isfinite(nxt["observation"]).all() and torch.isfinite(nxt["reward"]).all()
        fault = nxt["info", "physics_fault"]
        faults.append(fault)
        if fault.any():  # a faulted fish: terminated, reward 0 (every term), reset to rest
            assert nxt["terminated"][fault].all() and (nxt["reward"][fault] == 0).all()
            for t in TERMS:
                assert (nxt["info", f"reward_{t}"][fault] == 0).all()
            assert torch.isfinite(env.core.state[fault]).all()
            assert (nxt["observation"][fault][:, 1:4] == 0).all()  # vx, vy, omega of the reset fish
        td = nxt.clone()
        if nxt["done"].any():
            td["_reset"] = nxt["done"].clone()
            td = env.reset(td)
    assert torch.stack(faults).any()
    assert env.core.faults == int(torch.stack(faults).sum())  # counted from 0, one per faulted fish-step


def test_the_reward_gets_target_minus_actual_for_every_output():
    """Eq 22's errors are y* - y; with non-zero targets a flipped sign shows (squared, a zero target hides it)."""
    from fishrl.physics.muscle import inputs_from_voltages, muscle_voltages
    from fishrl.physics.state import IDX

    targets = {"omega": 0.3, "alpha": 0.2, "speed": 2.0}
    task = {"name": "yaw", "terminate_on_target": False, "terminate_on_speed": False, "targets": targets}
    core = make_core(task=task, reward={"Q": [2.0, 50.0, 200.0, 10.0]}, obs={"mode": "state"}, env={"num_envs": 2})
    action = torch.tensor([[25.0, -10.0], [-20.0, 25.0]])
    for _ in range(6):
        info = core.step(action)["info"]
    volts = muscle_voltages(action.double(), core.sim.p.V_max.double())
    _, terms = core.reward(
        core.heading_error(),
        0.3 - core.state[:, IDX["omega"]].double(),
        0.2 - core.out.alpha.double(),
        2.0 - core.out.speed.double(),
        volts,
        inputs_from_voltages(volts),
    )
    for name in ("yaw_rate", "angle_of_attack", "speed", "heading"):
        assert (terms[name] != 0).all(), name
        torch.testing.assert_close(info[f"reward_{name}"], terms[name].float(), rtol=1e-6, atol=0, msg=name)


def test_the_sim_config_and_episode_length_are_the_ones_given():
    task = {"name": "yaw", "terminate_on_target": False}
    core = make_core(sim={"t_a": 0.25, "t_s": 0.005}, task=task, env={"num_envs": 1, "t_total": 0.25})
    assert (core.sim.sim.t_a, core.sim.sim.t_s) == (0.25, 0.005)  # not the defaults (0.5, 0.01)
    assert core.max_steps == 1  # an episode as short as one action step is one step, not two
    core.step(torch.zeros(1, 2))
    assert core.truncated.all()
    assert make_core(env={"num_envs": 1, "t_total": 0.1}).max_steps == 1  # shorter than a step: still one


def test_waypoints_env_reports_progress():
    core = make_core(
        task={"name": "waypoints", "waypoints": [[0.0, 0.5], [5.0, 5.0]]},
        obs={"mode": "state"},
        env={"num_envs": 1},
    )
    out = core.reset()
    assert out["info"]["waypoint"].item() == 1  # the start is within 1 cm of the first waypoint


@pytest.mark.slow
def test_third_party_library_trains_unmodified(tmp_path, monkeypatch):
    """Stable-Baselines3 TD3 learns for a few hundred steps on the gymnasium envs as registered."""
    sb3 = pytest.importorskip("stable_baselines3")
    monkeypatch.setenv("SB3_LOGDIR", str(tmp_path))  # its logger makes a folder per learn(), in /tmp by default
    env = gym.make("fishrl/FishYaw-v0", obs="state")
    model = sb3.TD3("MlpPolicy", env, learning_starts=50, batch_size=32, buffer_size=1000, seed=0, device="cpu")
    model.learn(total_timesteps=200)
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert env.action_space.contains(action)
    image_env = gym.make("fishrl/FishLine-v0")
    model = sb3.DDPG(
        "MultiInputPolicy", image_env, learning_starts=20, batch_size=8, buffer_size=200, seed=0, device="cpu"
    )
    model.learn(total_timesteps=40)


def test_domain_randomization_per_fish_in_range_seeded_and_in_the_physics():
    """env.randomize: each reset draws every reset fish's factors inside its range, different per
    fish, the same for the same seed; the simulator's table holds nominal x factor (the rest is
    untouched); a partial reset redraws only those fish; and the physics sees it: under the same
    input, a heavier J_z turns slower."""
    from fishrl.config import PARAM_NAMES, FishParams

    ranges = {"J_z": [0.25, 4.0], "K_M": [0.8, 1.25]}

    def core(seed):
        c = make_core(
            task={"name": "yaw", "terminate_on_target": False},
            obs={"mode": "state"},
            env={"num_envs": 16, "t_total": 60.0, "randomize": ranges},
        )
        c.seed(seed)
        out = c.reset()
        return c, out

    (a, out), (b, _), (c, _) = core(3), core(3), core(4)
    f = a.randomizer.factors
    for i, (low, high) in enumerate(ranges.values()):
        assert ((f[:, i] >= low) & (f[:, i] <= high)).all() and len(set(f[:, i].tolist())) == 16
    assert f[:, 0].max() / f[:, 0].min() > 4  # spread over the range, not a corner of it
    torch.testing.assert_close(out["info"]["fish_J_z"], f[:, 0].float())
    nominal = FishParams()
    torch.testing.assert_close(a.sim.p.J_z.double(), nominal.J_z * f[:, 0])
    torch.testing.assert_close(a.sim.p.K_M.double(), nominal.K_M * f[:, 1])
    for name in set(PARAM_NAMES) - set(ranges):
        assert (getattr(a.sim.p, name) == torch.tensor(getattr(nominal, name), dtype=a.sim.dtype)).all(), name
    assert torch.equal(a.sim.table, b.sim.table) and not torch.equal(a.sim.table, c.sim.table)

    before = a.sim.table.clone()
    mask = torch.zeros(16, dtype=torch.bool)
    mask[:4] = True
    a.reset(mask)
    changed = (a.sim.table != before).any(-1)
    assert changed.tolist() == mask.tolist()
    torch.testing.assert_close(a.sim.p.J_z.double(), nominal.J_z * a.randomizer.factors[:, 0])  # not compounded

    th0 = a.state[:, 2].clone()
    for _ in range(3):
        a.step(torch.tensor([[25.0, 0.0]]).expand(16, 2))
    turned = (a.state[:, 2] - th0).abs()[torch.argsort(a.randomizer.factors[:, 0])]
    assert (turned[1:] < turned[:-1]).all(), turned  # heavier turns slower, fish by fish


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
