"""A native batched TorchRL environment over `FishCore` (partial resets, seeding, specs).

Keys: `pixels` (B, 1, 128, 128) uint8 (obs=pixels only), `observation` (B, n) float32 (what the
actor sees), `state` (B, 11) float32 (the vector plus psi1, psi1_dot, psi2, psi2_dot: privileged
input for critics), `action`
(B, 2) in [-V_max, V_max] V, `reward` (B, 1), `done`/`terminated`/`truncated` (B, 1) bool, and
`info/<name>` (B,) for each reward term, the pose, the heading error and task extras.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from fishrl.config import STATE_EXTRA_FIELDS, VECTOR_FIELDS
from fishrl.envs.core import FishCore, info_keys


class FishEnv(EnvBase):
    """TorchRL env; one instance simulates `core.batch_size` fish."""

    batch_locked = True

    def __init__(self, core: FishCore) -> None:
        super().__init__(device="cpu", batch_size=torch.Size([core.batch_size]))
        self.core = core
        self.t_a = core.sim.sim.t_a  # seconds per step
        b = core.batch_size
        obs = {
            "observation": Unbounded(shape=(b, core.vector_dim), dtype=torch.float32),
            "state": Unbounded(shape=(b, len(VECTOR_FIELDS) + len(STATE_EXTRA_FIELDS)), dtype=torch.float32),
        }
        if core.renderer is not None:
            size = core.obs_cfg.size
            channels = core.obs_cfg.channels
            obs["pixels"] = Bounded(low=0, high=255, shape=(b, channels, size, size), dtype=torch.uint8)
        info = {}
        for key in info_keys(core.task, core.randomizer.names if core.randomizer else ()):
            dtype = torch.bool if key == "physics_fault" else torch.float32
            info[key] = (
                Categorical(2, shape=(b,), dtype=torch.bool)
                if dtype == torch.bool
                else Unbounded(shape=(b,), dtype=dtype)
            )
        obs["info"] = Composite(info, shape=(b,))
        self.observation_spec = Composite(obs, shape=(b,))
        v_max = float(core.sim.p.V_max.min())
        self.action_spec = Bounded(low=-v_max, high=v_max, shape=(b, 2), dtype=torch.float32)
        self.reward_spec = Unbounded(shape=(b, 1), dtype=torch.float32)
        flag = Categorical(2, shape=(b, 1), dtype=torch.bool)
        self.done_spec = Composite(done=flag, terminated=flag.clone(), truncated=flag.clone(), shape=(b,))

    def _flags(self) -> dict[str, torch.Tensor]:
        term, trunc = self.core.terminated.unsqueeze(-1), self.core.truncated.unsqueeze(-1)
        return {"done": term | trunc, "terminated": term.clone(), "truncated": trunc.clone()}

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        mask = None
        if tensordict is not None and "_reset" in tensordict.keys():
            mask = tensordict.get("_reset").reshape(-1)
        out = self.core.reset(mask)
        return TensorDict({**out, **self._flags()}, batch_size=self.batch_size)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        out = self.core.step(tensordict.get("action"))
        out["reward"] = out["reward"].unsqueeze(-1)
        return TensorDict({**out, **self._flags()}, batch_size=self.batch_size)

    def get_rng_state(self) -> torch.Tensor:
        """The env's own generator (start headings), saved with the training state."""
        return self.core.generator.get_state()

    def set_rng_state(self, state: torch.Tensor) -> None:
        self.core.generator.set_state(state)

    def _set_seed(self, seed: int | None) -> None:
        if seed is not None:
            self.core.seed(seed)
