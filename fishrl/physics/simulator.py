"""Batched simulator: one fish and ten thousand fish run the same code path.

`FishSimulator` owns the parameter table and the numerical settings; its methods are pure
functions of `(state, action)` that return new tensors (no hidden state), so envs, tests and
benchmarks can call them freely.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import torch

from fishrl.errors import ConfigError, PhysicsError
from fishrl.physics.dynamics import Outputs, outputs, state_derivative
from fishrl.physics.integrator import STEPPERS
from fishrl.physics.muscle import muscle_voltages
from fishrl.physics.params import FishParams, ParamView, SimConfig, param_table
from fishrl.physics.state import STATE_DIM, STATE_FIELDS

PARALLEL_MIN_BATCH = 256  # below this, thread start-up costs more than it saves


@functools.cache
def _kernel():
    """The numba kernel module, or None when numba is missing (then only `eager` is available)."""
    try:
        from fishrl.physics import kernel
    except ImportError:  # pragma: no cover - numba is a declared dependency
        return None
    return kernel


class FishSimulator:
    """Integrates a batch of `batch_size` fish with per-fish parameters."""

    def __init__(
        self,
        params: FishParams | Sequence[FishParams] | torch.Tensor | None = None,
        sim: SimConfig | None = None,
        batch_size: int = 1,
    ) -> None:
        if not isinstance(batch_size, int) or batch_size < 1:
            raise ConfigError(f"batch_size = {batch_size!r} must be an integer >= 1.")
        self.sim = sim or SimConfig()
        self.batch_size = batch_size
        self.dtype = self.sim.dtype
        self.table = param_table(params if params is not None else FishParams(), batch_size, self.dtype)
        self.p = ParamView(self.table)
        self.backend = self._resolve_backend(self.sim.backend)
        self._stepper = STEPPERS[self.sim.integrator]
        self._no_record = None
        self._readings = (self.sim.angle_of_attack, self.sim.heating)

    @staticmethod
    def _resolve_backend(name: str) -> str:
        if name == "auto":
            return "numba" if _kernel() is not None else "eager"
        if name == "numba" and _kernel() is None:
            raise ConfigError("sim.backend = 'numba' but numba does not import; use sim.backend=eager.")
        return name

    # ------------------------------------------------------------------ model
    def derivative(self, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """d(state)/dt under the (clipped) action; the eager reference."""
        return state_derivative(state, muscle_voltages(action, self.p.V_max), self.p, *self._readings)

    def outputs(self, state: torch.Tensor) -> Outputs:
        """Joint angles and rates, angle of attack and speed of each fish."""
        return outputs(state, self.p, self.sim.angle_of_attack)

    # ------------------------------------------------------------------ time stepping
    def advance(
        self,
        state: torch.Tensor,
        action: torch.Tensor,
        n_steps: int | None = None,
        record: bool = False,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Hold `action` for `n_steps` physics steps (default: one action step, t_a / t_s).

        Returns the new state and, if `record`, the `(n_steps, B, 14)` states after each step.
        """
        n_steps = self.sim.steps_per_action if n_steps is None else int(n_steps)
        state, action = self._check(state, action)
        if self.backend == "numba":
            return self._advance_numba(state, action, n_steps, record)
        volts = muscle_voltages(action, self.p.V_max)

        def f(s: torch.Tensor) -> torch.Tensor:
            return state_derivative(s, volts, self.p, *self._readings)

        traj = []
        for _ in range(n_steps):
            state = self._stepper(f, state, self.sim.t_s)
            if record:
                traj.append(state)
        return state, (torch.stack(traj) if record else None)

    def rollout(
        self, state: torch.Tensor, actions: torch.Tensor, n_steps: int | None = None, t0: float = 0.0
    ) -> torch.Tensor:
        """Open-loop run: `actions` is `(n_actions, B, 2)`, each held for one action step.

        Returns the `(n_steps + 1, B, 14)` states at every physics step from `state` at t = t0
        (default n_steps: all actions). Stops with `PhysicsError` at the first non-finite action
        step; the states computed so far are attached to the error as `.trajectory`.
        """
        per_action = self.sim.steps_per_action
        n_steps = actions.shape[0] * per_action if n_steps is None else int(n_steps)
        if n_steps > actions.shape[0] * per_action:
            raise ConfigError(
                f"{n_steps} physics steps need {math.ceil(n_steps / per_action)} actions; got {actions.shape[0]}."
            )
        traj = [state.to(self.dtype).unsqueeze(0)]
        done = 0
        for k in range(math.ceil(n_steps / per_action)):
            steps = min(per_action, n_steps - done)
            state, chunk = self.advance(state, actions[k], steps, record=True)
            assert chunk is not None  # record=True
            traj.append(chunk)
            done += steps
            try:
                raise_if_nonfinite(state, t0 + done * self.sim.t_s)
            except PhysicsError as err:
                err.trajectory = torch.cat(traj)
                raise
        return torch.cat(traj)

    def _advance_numba(self, state, action, n_steps, record):
        kernel = _kernel()
        out = state.clone()
        b = out.shape[0]
        if record:
            traj = torch.empty(n_steps, b, STATE_DIM, dtype=self.dtype)
        else:
            if self._no_record is None:
                self._no_record = torch.empty(0, b, STATE_DIM, dtype=self.dtype)
            traj = self._no_record
        threads = self.sim.num_threads
        if threads > 1 and b >= PARALLEL_MIN_BATCH:
            import numba

            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
            fn = kernel.advance_parallel
        else:
            fn = kernel.advance_serial
        fn(
            out.numpy(),
            action.numpy(),
            self.table.numpy(),
            n_steps,
            float(self.sim.t_s),
            self.sim.integrator == "rk4",
            self.sim.angle_of_attack == "atan2",
            self.sim.heating == "per_muscle",
            traj.numpy(),
        )
        return out, (traj if record else None)

    def _check(self, state: torch.Tensor, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        shape = (self.batch_size, STATE_DIM)
        if tuple(state.shape) != shape:
            raise ConfigError(f"state has shape {tuple(state.shape)}; this simulator expects {shape}.")
        if tuple(action.shape) != (self.batch_size, 2):
            raise ConfigError(
                f"action has shape {tuple(action.shape)}; expected ({self.batch_size}, 2) = [u1, u2] in V."
            )
        return (
            state.to(self.dtype).contiguous(),
            action.to(self.dtype).contiguous(),
        )


def nonfinite_fish(state: torch.Tensor) -> torch.Tensor:
    """Indices of fish whose state holds NaN or inf."""
    return (~torch.isfinite(state).all(dim=-1)).nonzero().flatten()


def raise_if_nonfinite(state: torch.Tensor, t: float) -> None:
    bad = nonfinite_fish(state)
    if bad.numel():
        i = int(bad[0])
        fields = [n for n, ok in zip(STATE_FIELDS, torch.isfinite(state[i]).tolist()) if not ok]
        raise PhysicsError(
            f"non-finite state by t = {t:.2f} s for {bad.numel()} fish (first: fish {i}, fields "
            f"{fields}). Check the fish parameters (a tiny mass or inertia, a huge gain) or reduce "
            "sim.t_s."
        )
