"""Gymnasium front end: `fishrl/FishYaw-v0`, `fishrl/FishWaypoints-v0`, `fishrl/FishLine-v0`."""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from fishrl.config import obs_of
from fishrl.envs.core import FishCore
from fishrl.envs.factory import make_core
from fishrl.tasks import TASKS, make_task, task_config
from fishrl.tasks.yaw import YawTask


class FishGymEnv(gym.Env):
    """A soft robotic fish driven by four SCP muscles, steered from an overhead body image.

    Rajendran & Zhang (2022). The fish is a 3-link body (head, body, tail; 5 cm each) whose joints
    are bent by two antagonistic pairs of super-coiled-polymer muscles heated by voltage. Flapping
    the links makes thrust and yaw torque (Eqs 1-18, Table 1 as printed; see docs/reproduction.md).

    ## Action space
    `Box(-25, 25, (2,), float32)`: the inputs [u1, u2] in volts, held for one action step of 0.5 s
    (50 RK4 physics steps of 0.01 s).

    | idx | action | unit | effect |
    |---|---|---|---|
    | 0 | u1 = -V1 + V2 | V | u1 < 0 heats m1 (head bends to +psi1), u1 > 0 heats m2 |
    | 1 | u2 = -V3 + V4 | V | u2 > 0 heats m4 (tail bends to +psi2), u2 < 0 heats m3 |

    ## Observation space
    `obs="pixels"` (default): `Dict(image=Box(0, 255, (1, 128, 128), uint8), vector=Box(7,))`;
    `obs="state"`: `Box(11,)` (the vector, then psi1, psi1_dot, psi2, psi2_dot).
    `obs="pixels+temperatures"` or `"state+temperatures"` append the four muscle temperatures
    above ambient, dT1..dT4 / 50 degC, to the vector (`Box(11,)` and `Box(15,)`).

    The image is the body mask in the body frame (5 px/cm, head to the right) overlaid with the
    previous step's: 255 on the current body, 128 where only the previous body was, 0 elsewhere
    (Eq 21: z = clip(|4 Phi(t) - Phi(t - 0.5 s)| / 2, 0, 1) = image / 255).

    | idx | vector | unit |
    |---|---|---|
    | 0 | heading error theta_e = wrap(theta* - theta) | rad |
    | 1 | surge v_x (body frame) | cm/s |
    | 2 | sway v_y (body frame) | cm/s |
    | 3 | yaw rate omega | rad/s |
    | 4-6 | targets omega* = 0, v* = 2, alpha* = 0 | rad/s, cm/s, rad |
    | 7-10 | (obs="state") psi1, psi1_dot, psi2, psi2_dot | rad, rad/s |
    | last 4 | (obs="...+temperatures") dT1..dT4 / 50 | 50 degC |

    ## Rewards
    Eq 22: r = -eta (y_e^T Q y_e + v^T R v) with y = [theta, omega, alpha, v_total], eta =
    1.212e-7, Q = diag(2, 0.05, 2000, 0.01), R = diag(0.001, 0, 0.001, 0) on [V1, V2, V3, V4].
    `info` holds each term (`reward_heading`, `reward_yaw_rate`, `reward_angle_of_attack`,
    `reward_speed`, `reward_effort`; they sum to the reward), the pose and the task's extras.

    ## Starting state
    At rest (muscles relaxed, at ambient temperature). Yaw: x = y = 0, theta ~ U[-pi, pi],
    theta* = 0. Waypoints: the origin, heading 0. Line: the task's initial poses, cycled.

    ## Episode end
    Termination (yaw): |theta_e| <= 10 deg or v_total >= 2 cm/s (the paper's rule), or a
    non-finite / exploding physics state (`info["physics_fault"]`). Truncation: 300 s (600 steps).

    ## Arguments
    `gym.make("fishrl/FishYaw-v0", obs="pixels"|"state"[+"+temperatures"], fish={...}, sim={...}, task={...},
    reward={...}, t_total=300.0)`: each mapping overrides that config group's keys (conf/fish/,
    conf/task/<task>.yaml, ...), checked as the command line is; the episode is truncated after
    `t_total` seconds (`t_total / 0.5` steps).

    ## Reset options
    `reset(options={"theta": rad, "theta_star": rad})` (yaw) starts the fish at heading `theta`
    with target `theta_star`; `options={"pose": [x_cm, y_cm, theta_rad]}` (waypoints, line) sets
    the start pose. Unknown options are refused with the list of known ones.

    ## Rendering
    `render_mode="rgb_array"`: a colour frame, the world view (path so far, body, heading and target
    arrows, waypoints or line) beside the observation image, so a `RecordVideo` explains itself.

    ## Version history
    v0: first release.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}
    task_name = "yaw"  # the registered id's task; `task={...}` overrides its keys

    def __init__(
        self,
        task: str | Mapping[str, Any] | None = None,
        obs: str = "pixels",
        fish: Mapping[str, Any] | None = None,
        sim: Mapping[str, Any] | None = None,
        reward: Mapping[str, Any] | None = None,
        t_total: float = 300.0,
        render_mode: str | None = None,
        num_envs: int = 1,
    ) -> None:
        obs_cfg = obs_of(obs, name="obs")  # before any work: an unknown obs is refused (a ValueError)
        if isinstance(task, str):
            task = {"name": task}
        self.task_cfg = task_config({"name": self.task_name, **dict(task or {})})
        self.core: FishCore = make_core(
            fish=fish,
            sim=sim,
            task=self.task_cfg,
            reward=reward,
            obs=obs_cfg,
            env={"num_envs": num_envs, "t_total": t_total},
        )
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode = {render_mode!r}; choose one of {self.metadata['render_modes']} or None.")
        self.render_mode = render_mode
        v_max = float(self.core.sim.p.V_max[0])
        self.action_space = spaces.Box(-v_max, v_max, shape=(2,), dtype=np.float32)
        vector = spaces.Box(-np.inf, np.inf, shape=(self.core.vector_dim,), dtype=np.float32)
        if self.core.obs_cfg.images:
            size, channels = self.core.obs_cfg.size, self.core.obs_cfg.channels
            image = spaces.Box(0, 255, shape=(channels, size, size), dtype=np.uint8)
            self.observation_space = spaces.Dict({"image": image, "vector": vector})
        else:
            self.observation_space = vector
        self._default_task = self.core.task  # plain resets reuse it (reset() restarts its state)
        self.paths: list[list[tuple[float, float]]] = [[] for _ in range(num_envs)]  # swum so far, drawn by render()

    def _obs(self, out: dict[str, Any], i: int = 0):
        vector = out["observation"][i].numpy().astype(np.float32)
        if "pixels" in out:
            return {"image": out["pixels"][i].numpy(), "vector": vector}
        return vector

    @staticmethod
    def _info(out: dict[str, Any], i: int = 0) -> dict[str, Any]:
        return {k: v[i].item() for k, v in out["info"].items()}

    def task_for(self, options: Mapping[str, Any] | None):
        """The task config with the reset options applied (start pose, target) -> a task object."""
        if not options:
            return self._default_task
        options = dict(options)
        task_cls = TASKS.lookup(self.task_cfg.name)
        unknown = sorted(set(options) - set(task_cls.reset_options))
        if unknown:
            raise ValueError(
                f"reset options {unknown} are unknown for task {self.task_cfg.name!r}; "
                f"known: {list(task_cls.reset_options)}."
            )
        changes = task_cls.config_changes(options)
        cfg = dataclasses.replace(self.task_cfg, **changes) if changes else self.task_cfg
        return make_task(cfg, self.core.batch_size)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.core.seed(seed)
        self.core.task = self.task_for(options)
        out = self.core.reset()
        self.paths[0] = [self.position(out, 0)]
        return self._obs(out), self._info(out)

    def step(self, action):
        action = torch.as_tensor(np.asarray(action, dtype=np.float64)).reshape(1, 2)
        out = self.core.step(action)
        self.paths[0].append(self.position(out, 0))
        return (
            self._obs(out),
            float(out["reward"][0]),
            bool(self.core.terminated[0]),
            bool(self.core.truncated[0]),
            self._info(out),
        )

    @staticmethod
    def position(out: dict[str, Any], i: int) -> tuple[float, float]:
        """Fish `i`'s (x, y) in a step's output (FishVectorEnv keeps its paths with it too)."""
        return float(out["info"]["x"][i]), float(out["info"]["y"][i])

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return world_frame(self.core, 0, np.asarray(self.paths[0]))


VIEW_HALF_WIDTH_CM = 20.0


def world_frame(core: FishCore, i: int, path: np.ndarray) -> np.ndarray:
    """Fish `i` of `core` as an RGB frame: the world view (`render.animation.world_panel`, centred
    on the fish) beside its observation image (for obs=state, the body image it would see)."""
    import cv2

    from fishrl.render.animation import PANEL, frame_label, world_panel

    renderer = core.renderer or _state_renderer()
    o = core.out
    psi1, psi2 = float(o.psi1[i]), float(o.psi2[i])
    x, y, theta = (float(v) for v in core.state[i, :3])
    task = core.task
    current = int(task.current[i]) if hasattr(task, "current") else None  # the waypoint it heads for
    h = VIEW_HALF_WIDTH_CM
    bounds = ((x - h, x + h), (y - h, y + h))
    t = float(core.steps[i]) * core.sim.sim.t_a
    label = frame_label("", t, math.degrees(float(core.heading_error()[i])))
    theta_star = float(core.theta_star[i])
    left = world_panel(
        path,
        (x, y, theta),
        (psi1, psi2),
        renderer,
        bounds,
        label,
        theta_star,
        current_waypoint=current,
        **task.overlay(),
    )
    if core.renderer is not None:
        image = core.pixels[i]
    else:
        image = (renderer.masks(np.array([psi1]), np.array([psi2]))[0] * 255).astype(np.uint8)
    right = cv2.cvtColor(cv2.resize(image, (PANEL, PANEL), interpolation=cv2.INTER_NEAREST), cv2.COLOR_GRAY2RGB)
    return np.concatenate([left, right], 1)


@functools.cache
def _state_renderer():
    from fishrl.render import BodyRenderer

    return BodyRenderer()


class FishYawEnv(FishGymEnv):
    task_name = "yaw"


class FishWaypointsEnv(FishGymEnv):
    task_name = "waypoints"


class FishLineEnv(FishGymEnv):
    task_name = "line"


ENV_IDS = {
    "fishrl/FishYaw-v0": FishYawEnv,
    "fishrl/FishWaypoints-v0": FishWaypointsEnv,
    "fishrl/FishLine-v0": FishLineEnv,
}


def register_envs() -> None:
    """Register the three envs with gymnasium (idempotent). No TimeLimit wrapper: the env truncates
    at its own `t_total`. `gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`
    gives `FishVectorEnv`, N fish in one batched simulation."""
    for env_id, cls in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=f"fishrl.envs.gym_env:{cls.__name__}",
                vector_entry_point=functools.partial(FishVectorEnv, task_name=cls.task_name),
            )


class FishVectorEnv(gym.vector.VectorEnv):
    """`num_envs` fish in one batched simulation behind gymnasium's vector API, with its next-step
    autoreset: the step after an episode ends resets that fish (its action is ignored) and returns
    its first observation with reward 0 and both flags false. Same keyword arguments as the single
    env. Seeding follows gymnasium's vector convention: `reset(seed=s)` starts fish i as the single
    env's `reset(seed=s + i)`, and each fish's later episodes draw on from its own stream, as
    `SyncVectorEnv`'s sub-envs do (moving targets, `task.retarget_prob`, draw from one shared stream)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self, num_envs: int = 1, task: str | Mapping[str, Any] | None = None, task_name: str = "yaw", **kwargs: Any
    ) -> None:
        task = {"name": task} if isinstance(task, str) else {"name": task_name, **dict(task or {})}
        self._env = FishGymEnv(task=task, num_envs=num_envs, **kwargs)
        self.num_envs = num_envs
        self.render_mode = self._env.render_mode
        self.single_observation_space = self._env.observation_space
        self.single_action_space = self._env.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._generators: list[torch.Generator] | None = None  # fish i's stream, once seeded

    @property
    def core(self) -> FishCore:
        return self._env.core

    def _obs(self, out: dict[str, Any]):
        vector = out["observation"].numpy().astype(np.float32)
        if "pixels" in out:
            return {"image": out["pixels"].numpy(), "vector": vector}
        return vector

    def _info(self, out: dict[str, Any]) -> dict[str, Any]:
        info = {k: v.numpy().copy() for k, v in out["info"].items()}
        info.update({f"_{k}": np.ones(self.num_envs, dtype=bool) for k in out["info"]})
        return info

    def _reset_fish(self, mask: np.ndarray) -> dict[str, Any]:
        """Start new episodes for the fish in `mask`, each drawing from its own generator once seeded
        (one masked reset per fish: a batched draw would interleave the fish's streams)."""
        if self._generators is None:
            return self.core.reset(torch.from_numpy(mask))
        shared, out = self.core.generator, None
        for i in np.flatnonzero(mask):
            self.core.generator = self._generators[i]
            out = self.core.reset(torch.from_numpy(np.arange(self.num_envs) == i))
        self.core.generator = shared
        task = self.core.task
        if isinstance(task, YawTask) and task.generator is not None:  # moving targets: the shared stream
            task.generator = shared
        assert out is not None, "a reset of no fish"
        return out

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self.core.seed(seed)
            self._generators = [torch.Generator().manual_seed(seed + i) for i in range(self.num_envs)]
        self.core.task = self._env.task_for(options)
        out = self._reset_fish(np.ones(self.num_envs, dtype=bool))
        self._autoreset[:] = False
        self._env.paths = [[self._env.position(out, i)] for i in range(self.num_envs)]
        return self._obs(out), self._info(out)

    def step(self, actions):
        actions = torch.as_tensor(np.asarray(actions, dtype=np.float64)).reshape(self.num_envs, 2)
        out = self.core.step(actions)
        rewards = out["reward"].double().numpy().copy()
        terminated, truncated = self.core.terminated.numpy().copy(), self.core.truncated.numpy().copy()
        done = self._autoreset.copy()
        if done.any():  # next-step autoreset: these fish start over instead of stepping
            started = self._reset_fish(done)
            for key, value in started["info"].items():
                out["info"][key] = torch.where(torch.from_numpy(done), value, out["info"][key])
            out.update({k: v for k, v in started.items() if k != "info"})
            rewards[done], terminated[done], truncated[done] = 0.0, False, False
        for i in range(self.num_envs):
            xy = self._env.position(out, i)
            self._env.paths[i] = [xy] if done[i] else [*self._env.paths[i], xy]
        self._autoreset = terminated | truncated
        return self._obs(out), rewards, terminated, truncated, self._info(out)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return tuple(world_frame(self.core, i, np.asarray(self._env.paths[i])) for i in range(self.num_envs))
