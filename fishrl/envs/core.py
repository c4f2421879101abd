"""The environment's logic for a batch of fish, shared by the TorchRL and gymnasium front ends.

`FishCore` owns time: it holds each fish's physics state, step count, previous body mask and
target, and turns an action into the next observation, the reward and its terms, and the episode
flags. It is plain tensors in and out (no TorchRL or gymnasium types), so both wrappers stay thin.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from fishrl.config import TEMPERATURE_SCALE, VECTOR_FIELDS, EnvConfig, FishParams, ObsConfig, SimConfig
from fishrl.envs.randomization import FishRandomizer
from fishrl.errors import ConfigError
from fishrl.physics import FishSimulator, rest_state
from fishrl.physics.muscle import inputs_from_voltages, muscle_voltages
from fishrl.physics.params import PARAM_INDEX
from fishrl.physics.state import BODY_VELOCITY, IDX, TEMPERATURES
from fishrl.render import BodyRenderer, overlay
from fishrl.render.camera import CameraRenderer
from fishrl.reward import TERMS, LQRReward
from fishrl.tasks import Task, wrap_angle

MAX_YAW_RATE = 1.0e3  # rad/s: far beyond anything the model reaches (|omega| < 50); a blow-up


class FishCore:
    """Batched fish environment logic (see module docstring)."""

    def __init__(
        self,
        task: Task,
        reward: LQRReward,
        fish: FishParams | torch.Tensor | None = None,
        sim: SimConfig | None = None,
        obs: ObsConfig | None = None,
        env: EnvConfig | None = None,
    ) -> None:
        self.env_cfg = env or EnvConfig()
        self.batch_size = self.env_cfg.num_envs
        if task.batch_size != self.batch_size:
            raise ConfigError(f"task has batch {task.batch_size} but env.num_envs = {self.batch_size}.")
        self.task, self.reward = task, reward
        self.obs_cfg = obs or ObsConfig()
        self.sim = FishSimulator(fish if fish is not None else FishParams(), sim or SimConfig(), self.batch_size)
        self.renderer = BodyRenderer(self.obs_cfg.render) if self.obs_cfg.images else None
        cam = self.obs_cfg.camera
        self.camera = CameraRenderer(self.obs_cfg.size, cam) if self.obs_cfg.mode == "camera" else None
        self.max_steps = max(1, round(self.env_cfg.t_total / self.sim.sim.t_a))
        self.generator = torch.Generator().manual_seed(self.env_cfg.seed)
        b, size = self.batch_size, self.obs_cfg.size
        self.state = rest_state(b, self.sim.dtype)
        self.out = self.sim.outputs(self.state)  # joint angles etc. of `state`, computed once per step
        self.steps = torch.zeros(b, dtype=torch.long)
        self.theta_star = torch.zeros(b, dtype=torch.float64)
        self.prev_mask = np.zeros((b, size, size), dtype=np.uint8)
        self.pixels = np.zeros((b, size, size), dtype=np.uint8)
        if self.camera is not None:  # the camera frame's channel, and the positions its path draws
            self.past_views = np.zeros((b, cam.lag_steps, size, size), dtype=np.uint8)  # oldest first
            self.view = np.zeros((b, size, size), dtype=np.uint8)
            self.trail = np.zeros((b, cam.trail_steps, 2), dtype=np.float64)
        self.terminated = torch.zeros(b, dtype=torch.bool)
        self.truncated = torch.zeros(b, dtype=torch.bool)
        self.faults = 0
        lengths = self.sim.table.double().numpy()
        self._link_lengths = [lengths[:, PARAM_INDEX[k]] for k in ("l1", "l2", "l3")]  # cm, per fish
        self._vector_index = [VECTOR_FIELDS.index(f) for f in self.obs_cfg.vector_fields if f in VECTOR_FIELDS]
        ranges = self.env_cfg.randomize
        self.randomizer = FishRandomizer(self.sim.table, ranges) if ranges else None

    # ------------------------------------------------------------------ API
    @property
    def vector_dim(self) -> int:
        return len(self.obs_cfg.vector_fields)

    def seed(self, seed: int) -> None:
        self.generator.manual_seed(int(seed))

    def reset(self, mask: torch.Tensor | None = None) -> dict[str, Any]:
        """Start new episodes for the fish in `mask` (all when None); returns everyone's observation."""
        mask = torch.ones(self.batch_size, dtype=torch.bool) if mask is None else mask.reshape(-1).bool()
        n = int(mask.sum())
        if n:
            pose = self.task.reset(mask, self.generator)
            if self.randomizer is not None:
                self.randomizer.reset(mask, self.generator)
            self.state[mask] = rest_state(n, self.sim.dtype, pose[:, 0], pose[:, 1], pose[:, 2])
            self.steps[mask] = 0
            self.terminated[mask] = False
            self.truncated[mask] = False
            self.out = self.sim.outputs(self.state)
            self.theta_star = torch.where(mask, self.task.target_heading(self._pose(), mask), self.theta_star)
            if self.renderer is not None:
                idx = mask.nonzero().flatten().numpy()
                outlines = self._outlines(idx)
                body = self.renderer.fill(outlines)
                self.prev_mask[idx] = body
                self.pixels[idx] = overlay(body, body)
                if self.camera is not None:
                    self.trail[idx] = self.state[idx, : IDX["y"] + 1].double().numpy()[:, None, :]
                    view = self._views(outlines, idx)
                    self.past_views[idx] = view[:, None]
                    self.view[idx] = overlay(view, view)
        zeros = torch.zeros(self.batch_size, dtype=torch.float32)
        info = {f"reward_{t}": zeros for t in TERMS}
        info.update(self._task_info(), physics_fault=torch.zeros(self.batch_size, dtype=torch.bool))
        return {**self.observe(), "info": info}

    def step(self, action: torch.Tensor) -> dict[str, Any]:
        """Advance every fish by one action step (t_a) under `action` `(B, 2)` in V."""
        action = torch.as_tensor(action).reshape(self.batch_size, 2)
        new_state, _ = self.sim.advance(self.state, action)
        bad = ~torch.isfinite(new_state).all(dim=-1) | (new_state[:, IDX["omega"]].abs() > MAX_YAW_RATE)
        if bad.any():  # fail those episodes instead of feeding NaN to the learner
            self.faults += int(bad.sum())
            new_state[bad] = rest_state(int(bad.sum()), self.sim.dtype)
        self.state = new_state
        self.steps += 1
        self.theta_star = self.task.target_heading(self._pose())
        self.out = out = self.sim.outputs(self.state)
        heading_error = self.heading_error()
        targets = self.task.targets
        volts = muscle_voltages(action.double(), self.sim.p.V_max.double())
        clipped = inputs_from_voltages(volts)
        reward, terms = self.reward(
            heading_error,
            targets.omega - self.state[:, IDX["omega"]].double(),
            targets.alpha - out.alpha.double(),
            self.task.speed_target - out.speed.double(),
            volts,
            clipped,
            self.task.speed_target,
        )
        reward = torch.where(bad, torch.zeros_like(reward), reward)
        self.terminated = self.task.terminated(heading_error, out.speed.double()) | bad
        self.truncated = (self.steps >= self.max_steps) & ~self.terminated
        if self.renderer is not None:
            outlines = self._outlines(None)
            body = self.renderer.fill(outlines)
            self.pixels = overlay(body, self.prev_mask)
            self.prev_mask = body
        if self.camera is not None:
            view = self._views(outlines, None)
            self.view = overlay(view, self.past_views[:, 0])  # the frame lag_steps before
            self.past_views = np.concatenate([self.past_views[:, 1:], view[:, None]], 1)
            self.trail = np.concatenate([self.trail[:, 1:], self.state[:, None, : IDX["y"] + 1].double().numpy()], 1)
        info = {f"reward_{t}": torch.where(bad, 0.0, v).float() for t, v in terms.items()}
        info.update(self._task_info(), physics_fault=bad)
        return {**self.observe(), "reward": reward.float(), "info": info}

    def observe(self) -> dict[str, torch.Tensor]:
        s = self.state
        targets = self.task.targets
        b = self.batch_size
        cols = [self.heading_error().float(), *s[:, BODY_VELOCITY].float().unbind(-1)]
        speed = self.task.speed_target.float()
        cols += [
            torch.full((b,), targets.omega, dtype=torch.float32),
            speed,
            torch.full((b,), targets.alpha, dtype=torch.float32),
        ]
        o = self.out
        joints = [o.psi1.float(), o.psi1_dot.float(), o.psi2.float(), o.psi2_dot.float()]
        state = torch.stack(cols + joints, -1)
        # `state` is the privileged physical state (vector + joint angles and rates) for critics
        if self.obs_cfg.mode == "state":
            vector = state.clone()
        else:  # the fields obs=pixels (all seven) or obs=camera (the command) reads
            vector = state[:, self._vector_index]
        if self.obs_cfg.temperatures:
            vector = torch.cat([vector, s[:, TEMPERATURES].float() / TEMPERATURE_SCALE], -1)
        obs = {"observation": vector, "state": state}
        if self.camera is not None:
            obs["pixels"] = torch.from_numpy(np.stack([self.pixels, self.view], 1))
        elif self.renderer is not None:
            obs["pixels"] = torch.from_numpy(self.pixels.copy()).unsqueeze(1)
        return obs

    def heading_error(self) -> torch.Tensor:
        """theta_e = wrap(theta* - theta) of every fish, in (-pi, pi] (rad)."""
        return wrap_angle(self.theta_star - self.state[:, IDX["theta"]].double())

    # ------------------------------------------------------------------ helpers
    def _pose(self) -> torch.Tensor:
        return self.state[:, : IDX["theta"] + 1].double()

    def _outlines(self, idx: np.ndarray | None) -> np.ndarray:
        """Body outline polygons (body frame) of all fish, or of the fish at `idx`: the body image
        and the camera frame are drawn from the same ones."""
        out = self.out
        args = [out.psi1.double().numpy(), out.psi2.double().numpy(), *self._link_lengths]
        if idx is not None:
            args = [a[idx] for a in args]
        assert self.renderer is not None, "obs=state draws no images"
        return self.renderer.polygons(*args)

    def _views(self, outlines: np.ndarray, idx: np.ndarray | None) -> np.ndarray:
        """Camera masks of the fish whose `outlines` are given (all, or those at `idx`): outline,
        recent path, heading to hold."""
        assert self.camera is not None, "only obs=camera has a camera"
        pose = self._pose().numpy()
        star = self.theta_star.double().numpy()
        trail = self.trail - pose[:, None, :2]
        if idx is not None:
            pose, star, trail = pose[idx], star[idx], trail[idx]
        return self.camera.masks(outlines, pose[:, 2], trail, star)

    def _task_info(self) -> dict[str, torch.Tensor]:
        theta = self.state[:, IDX["theta"]].double()
        info = {
            "theta_error": self.heading_error().float(),
            "theta_target": self.theta_star.float(),
            "x": self.state[:, IDX["x"]].float(),
            "y": self.state[:, IDX["y"]].float(),
            "theta": theta.float(),
        }
        for key, value in self.task.info().items():
            info[key] = value.float()
        if self.randomizer is not None:
            info.update(self.randomizer.info())
        return info


def info_keys(task: Task, randomized: tuple[str, ...] = ()) -> tuple[str, ...]:
    """Names of the per-step info entries for this task (reward terms, pose, task extras, and the
    factor drawn for each `randomized` fish parameter)."""
    return (
        *(f"reward_{t}" for t in TERMS),
        "theta_error",
        "theta_target",
        "x",
        "y",
        "theta",
        *task.info().keys(),
        *(f"fish_{n}" for n in randomized),
        "physics_fault",
    )
