"""A batched evaluation's records (`Rollout`) and the loop that makes them (`run_policy`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from tensordict import TensorDict
from torchrl.envs.utils import step_mdp

from fishrl.config import STATE_EXTRA_FIELDS, VECTOR_FIELDS
from fishrl.run.signals import stop_if_asked

Policy = Callable[[TensorDict], torch.Tensor]
"""Any callable `(TensorDict of observations) -> (B, 2) actions` (`fishrl.eval.policies` makes them)."""


@dataclass
class Rollout:
    """Per-step records of a batched evaluation: arrays `(T + 1, B)` from t = 0."""

    t: np.ndarray
    frames: dict[str, np.ndarray]

    @property
    def faulted(self) -> np.ndarray:
        """`(B,)`: whether each fish's physics failed (non-finite or exploding state) at any step.
        The env puts such a fish back at rest at heading 0, which is the default target, so
        what follows the fault is not the policy's doing: a faulted case is scored as failed."""
        return np.asarray(self._faults().any(axis=0))

    def _faults(self) -> np.ndarray:
        """`(T + 1, B)` physics faults; none where the rollout recorded none (one built by hand)."""
        any_frame = next(iter(self.frames.values()))
        return self.frames.get("physics_fault", np.zeros(any_frame.shape)).astype(bool)

    def first_fault(self) -> np.ndarray:
        """`(B,)`: the row of each fish's first physics fault (T + 1 where it has none)."""
        fault = self._faults()
        return np.where(fault.any(axis=0), fault.argmax(axis=0), len(self.t))

    def table(self, case_names: list[str]) -> pd.DataFrame:
        """Long format: one row per (case, time)."""
        parts = []
        for b, name in enumerate(case_names):
            d = {"case": name, "t": self.t}
            d.update({k: v[:, b] for k, v in self.frames.items()})
            parts.append(pd.DataFrame(d))
        return pd.concat(parts, ignore_index=True)


def run_policy(env, policy: Policy, n_steps: int) -> Rollout:
    """Roll `policy` for `n_steps` action steps on `env`, the TorchRL env training collects from
    (without its training transforms; no auto-reset: episodes run to their end).

    Row k holds the state at t_k, the input applied from t_k on (as in `fishrl-simulate`'s CSV; the
    last row repeats the last input) and the reward received on arriving at t_k.

    Why not TorchRL's `env.rollout(n_steps, policy, break_when_any_done=False)`: it stacks every key
    of every step, the images included (a pixel yaw grid: 36 fish x 121 steps x 16 KB, the
    robustness suite three times that), where the suites need ten numbers per fish and step.
    """
    td = env.reset()
    if hasattr(policy, "reset"):
        policy.reset()
    keys = ["x", "y", "theta", "theta_error", "theta_target"]
    keys += [k for k in ("cte", "waypoint", "waypoints_reached") if ("info", k) in td.keys(True)]
    frames: dict[str, list] = {k: [] for k in [*keys, "psi1", "psi2", "reward", "physics_fault"]}
    actions = []
    psi1, psi2 = ((VECTOR_FIELDS + STATE_EXTRA_FIELDS).index(k) for k in ("psi1", "psi2"))  # in `state`

    def record(td: TensorDict, reward: np.ndarray) -> None:
        for k in keys:
            frames[k].append(td["info", k].double().numpy())
        frames["psi1"].append(td["state"][:, psi1].double().numpy())
        frames["psi2"].append(td["state"][:, psi2].double().numpy())
        frames["reward"].append(reward)
        frames["physics_fault"].append(td["info", "physics_fault"].numpy().astype(np.float64))

    record(td, np.zeros(env.batch_size.numel()))
    for _ in range(n_steps):
        stop_if_asked()  # a stop signal whose exception a C callback swallowed (fishrl.run.signals)
        with torch.no_grad():
            action = policy(td)
        actions.append(action.double().numpy())
        td = env.step(td.set("action", action))
        record(td["next"], td["next", "reward"].squeeze(-1).double().numpy())
        td = step_mdp(td)
    u = np.stack(actions + actions[-1:]) if actions else np.zeros((1, env.batch_size.numel(), 2))
    arrays = {k: np.stack(v) for k, v in frames.items()}
    arrays.update(u1=u[..., 0], u2=u[..., 1])
    return Rollout(np.arange(n_steps + 1) * env.t_a, arrays)
