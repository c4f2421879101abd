"""Gymnasium front end: `fishrl/FishYaw-v0`, `fishrl/FishWaypoints-v0`, `fishrl/FishLine-v0`."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import torch
from gymnasium import spaces

from fishrl.envs.core import FishCore
from fishrl.envs.factory import make_core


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
    `gym.make("fishrl/FishYaw-v0", obs="pixels"|"state", fish={...}, sim={...}, task={...},
    reward={...}, t_total=300.0)`: each mapping overrides that config group (see conf/).

    ## Version history
    v0: first release.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(
        self,
        task: str = "yaw",
        obs: str = "pixels",
        fish: dict | None = None,
        sim: dict | None = None,
        task_cfg: dict | None = None,
        reward: dict | None = None,
        t_total: float = 300.0,
        render_mode: str | None = None,
    ) -> None:
        self.core: FishCore = make_core(
            fish=fish,
            sim=sim,
            task={"name": task, **(task_cfg or {})},
            reward=reward,
            obs={"mode": obs},
            env={"num_envs": 1, "t_total": t_total},
        )
        self.render_mode = render_mode
        v_max = float(self.core.sim.p.V_max[0])
        self.action_space = spaces.Box(-v_max, v_max, shape=(2,), dtype=np.float32)
        vector = spaces.Box(-np.inf, np.inf, shape=(self.core.vector_dim,), dtype=np.float32)
        if obs == "pixels":
            size = self.core.obs_cfg.size
            image = spaces.Box(0, 255, shape=(1, size, size), dtype=np.uint8)
            self.observation_space = spaces.Dict({"image": image, "vector": vector})
        else:
            self.observation_space = vector

    def _obs(self, out: dict[str, Any]):
        vector = out["observation"][0].numpy().astype(np.float32)
        if "pixels" in out:
            return {"image": out["pixels"][0].numpy(), "vector": vector}
        return vector

    @staticmethod
    def _info(out: dict[str, Any]) -> dict[str, Any]:
        return {k: v[0].item() for k, v in out["info"].items()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.core.seed(seed)
        out = self.core.reset()
        return self._obs(out), self._info(out)

    def step(self, action):
        action = torch.as_tensor(np.asarray(action, dtype=np.float64)).reshape(1, 2)
        out = self.core.step(action)
        return (
            self._obs(out),
            float(out["reward"][0]),
            bool(self.core.terminated[0]),
            bool(self.core.truncated[0]),
            self._info(out),
        )

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        frame = self.core.pixels[0] if self.core.renderer is not None else None
        if frame is None:
            from fishrl.render import BodyRenderer

            o = self.core.sim.outputs(self.core.state)
            frame = BodyRenderer().masks(o.psi1.numpy(), o.psi2.numpy())[0] * 255
        return np.repeat(frame[:, :, None], 3, axis=2)


ENV_IDS = {"fishrl/FishYaw-v0": "yaw", "fishrl/FishWaypoints-v0": "waypoints", "fishrl/FishLine-v0": "line"}


def register_envs() -> None:
    """Register the three envs with gymnasium (idempotent)."""
    for env_id, task in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="fishrl.envs.gym_env:FishGymEnv",
                kwargs={"task": task},
                max_episode_steps=600,
            )
