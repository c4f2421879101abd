"""Parameters of the fish (Table 1 of the paper, as printed) and of the numerical simulation.

All mechanical numbers are used in one g-cm-s system exactly as Table 1 prints them, and the
electro-thermal ones in V, ohm, W*s/degC, W/degC and degC (SPEC "Units"): no conversion anywhere.

`FishParams` holds one fish. A batch of fish is a `(B, P)` tensor (`ParamTable`) whose columns are
the fields of `FishParams` in order, so fish in one batch may differ (domain randomization,
parameter sweeps in one batch).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import torch

from fishrl.errors import ConfigError, unknown_key_message

_POSITIVE = "must be > 0"
_NON_NEGATIVE = "must be >= 0"


@dataclass(frozen=True)
class FishParams:
    """One fish. Defaults are Table 1 as printed (config `fish=paper`)."""

    # --- geometry
    l1: float = 5.0
    """|l1|, head link length (cm)."""
    l2: float = 5.0
    """|l2|, body link length (cm). Rest length of muscle pair 1 is l1 + l2, of pair 2 l2 + l3."""
    l3: float = 5.0
    """|l3|, tail link length (cm)."""
    # --- rigid body and hydrodynamics (Eqs 8-16)
    M_f: float = 10.0
    """Mass of the fish (g)."""
    M_x: float = 0.85
    """Added mass along the body x axis (g)."""
    M_y: float = 1.25
    """Added mass along the body y axis (g)."""
    J_z: float = 0.0035
    """Mass moment of inertia about z (g cm^2)."""
    K_D: float = 0.5
    """Drag coefficient of the body (g/cm, 'g.cm^2' in Table 1): F_D = (K_D + K_Da a^2) v^2."""
    K_Da: float = 0.0007
    """Drag coefficient along the angle of attack (per rad^2)."""
    K_L: float = 2.17
    """Lift coefficient: F_L = K_L alpha v^2."""
    K_j1: float = 0.004
    """Thrust coefficient of joint j1: F_T1 = K_j1 |l1| psi1_dot^2."""
    K_j2: float = 0.05
    """Thrust coefficient of joint j2: F_T2 = K_j2 |l3| psi2_dot^2."""
    K_M: float = 0.00105
    """Quadratic yaw damping: M_Dz = -K_M omega |omega|."""
    K_M1: float = 0.25
    """Moment arm of the j1 thrust (cm)."""
    K_M2: float = 0.25
    """Moment arm of the j2 thrust (cm)."""
    # --- SCP muscles (Eqs 4-7)
    M_m: float = 0.05
    """Mass of one SCP actuator (g)."""
    R_m: float = 8.0
    """Electrical resistance (ohm)."""
    C_th: float = 0.5
    """Thermal mass (W s / degC)."""
    lam: float = 0.85
    """Absolute thermal conductivity lambda (W / degC)."""
    k_m: float = 1.65
    """Mean stiffness (as printed, 'N/m')."""
    b_m: float = 1.1
    """Damping coefficient (as printed, 'N s/m')."""
    c_m: float = 0.03
    """Thermal constant (as printed, 'N/degC')."""
    T0: float = 25.0
    """Ambient temperature (degC); the state holds temperatures above it."""
    V_max: float = 25.0
    """Largest voltage on one muscle (V); inputs are clipped to [-V_max, V_max]."""
    psi_dot_eps: float = 0.05
    """Regularization of the flap rate at psi = 0 (SPEC 'Geometry'): sqrt(sin^2 psi + eps^2).

    Must be > 0: at eps = 0 the rate is 0/0 at rest (the paper's literal Eqs 17-18)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(
                    f"fish.{f.name} = {value!r} ({type(value).__name__}) must be a number, "
                    f"e.g. fish.{f.name}={f.default}."
                )
            if not math.isfinite(value):
                raise ConfigError(f"fish.{f.name} = {value!r} must be finite.")
            rule = _RULES.get(f.name, _POSITIVE)
            bad = value <= 0 if rule == _POSITIVE else value < 0
            if rule is not None and bad:
                raise ConfigError(
                    f"fish.{f.name} = {value!r} {rule} (Table 1 value: {f.default}). "
                    f"Set fish.{f.name} to a physical value."
                )

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None = None, **overrides: Any) -> FishParams:
        """Build from a plain mapping (e.g. the Hydra group `fish`), rejecting unknown keys."""
        data = dict(cfg or {})
        data.update(overrides)
        data.pop("name", None)  # the config's label, not a parameter
        valid = {f.name for f in fields(cls)}
        for key in data:
            if key not in valid:
                raise ConfigError(unknown_key_message("fish", key, valid))
        return cls(**{k: float(v) if isinstance(v, int) and not isinstance(v, bool) else v for k, v in data.items()})

    def replace(self, **changes: Any) -> FishParams:
        return dataclasses.replace(self, **changes)

    def to_table(self, batch_size: int = 1, dtype: torch.dtype = torch.float32) -> torch.Tensor:
        """A `(batch_size, P)` parameter table with this fish in every row."""
        row = torch.tensor([getattr(self, n) for n in PARAM_NAMES], dtype=dtype)
        return row.expand(batch_size, -1).contiguous()


# Which fields must be positive (default), non-negative, or are free.
_RULES: dict[str, str | None] = {
    "K_Da": _NON_NEGATIVE,
    "K_L": _NON_NEGATIVE,
    "K_j1": _NON_NEGATIVE,
    "K_j2": _NON_NEGATIVE,
    "K_M": _NON_NEGATIVE,
    "K_M1": _NON_NEGATIVE,
    "K_M2": _NON_NEGATIVE,
    "b_m": _NON_NEGATIVE,
    "c_m": _NON_NEGATIVE,
    "K_D": _NON_NEGATIVE,
    "T0": None,
}

PARAM_NAMES: tuple[str, ...] = tuple(f.name for f in fields(FishParams))
PARAM_INDEX: dict[str, int] = {n: i for i, n in enumerate(PARAM_NAMES)}


def stack_params(fish: Sequence[FishParams], dtype: torch.dtype = torch.float32) -> torch.Tensor:
    """A `(len(fish), P)` table: one row per fish, so each fish of a batch has its own model."""
    if not fish:
        raise ConfigError("stack_params needs at least one FishParams.")
    return torch.cat([f.to_table(1, dtype) for f in fish], dim=0)


def param_table(
    params: FishParams | Sequence[FishParams] | torch.Tensor,
    batch_size: int,
    dtype: torch.dtype,
) -> torch.Tensor:
    """Normalize any accepted parameter form to a contiguous `(batch_size, P)` table."""
    if isinstance(params, FishParams):
        return params.to_table(batch_size, dtype)
    if isinstance(params, torch.Tensor):
        table = params.to(dtype)
    else:
        table = stack_params(list(params), dtype)
    if table.ndim != 2 or table.shape[1] != len(PARAM_NAMES):
        raise ConfigError(
            f"parameter table has shape {tuple(table.shape)}; expected (B, {len(PARAM_NAMES)}) "
            f"with columns {PARAM_NAMES}."
        )
    if table.shape[0] == 1 and batch_size != 1:
        table = table.expand(batch_size, -1)
    if table.shape[0] != batch_size:
        raise ConfigError(
            f"parameter table has {table.shape[0]} rows but the batch has {batch_size} fish; "
            "give one row per fish or a single row for all."
        )
    return table.contiguous()


class ParamView:
    """Attribute access to the columns of a `(B, P)` table: `p.J_z` is a `(B,)` tensor."""

    __slots__ = ("table", "_columns")

    def __init__(self, table: torch.Tensor) -> None:
        self.table = table
        self._columns = dict(zip(PARAM_NAMES, table.unbind(-1)))

    def __getattr__(self, name: str) -> torch.Tensor:
        try:
            return self._columns[name]
        except KeyError:
            raise AttributeError(name) from None


INTEGRATORS = ("rk4", "euler")
PRECISIONS = {"float32": torch.float32, "float64": torch.float64}
BACKENDS = ("auto", "numba", "eager")
ANGLE_OF_ATTACK = ("atan2", "atan")
HEATING = ("per_muscle", "pair_input")


@dataclass(frozen=True)
class SimConfig:
    """How the model is integrated (config group `sim`)."""

    t_s: float = 0.01
    """Physics time step (s)."""
    t_a: float = 0.5
    """Action time step (s): the input is held for t_a / t_s physics steps."""
    integrator: str = "rk4"
    """'rk4' (classical Runge-Kutta, default) or 'euler' (explicit)."""
    precision: str = "float32"
    """'float32' (default) or 'float64'."""
    backend: str = "auto"
    """'numba' (fused kernel), 'eager' (torch reference) or 'auto' (numba when it imports)."""
    num_threads: int = 1
    """Threads for the fused kernel (1 is fastest when another process shares a 2-core machine)."""
    angle_of_attack: str = "atan2"
    """Reading of alpha = tan^-1(v_y / v_x): 'atan2' (SPEC: drag opposes motion in every
    direction) or 'atan' (the paper's literal arctan of the ratio, alpha in (-pi/2, pi/2))."""
    heating: str = "per_muscle"
    """Reading of Eq 6: 'per_muscle' (SPEC: muscle i heats from its own V_i^2) or 'pair_input'
    (the paper's literal u_pair^2 for both muscles of a pair; the pair's forces then cancel)."""

    def __post_init__(self) -> None:
        for key in ("t_s", "t_a"):
            value = getattr(self, key)
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not value > 0:
                raise ConfigError(f"sim.{key} = {value!r} must be a positive number of seconds.")
        ratio = self.t_a / self.t_s
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
            raise ConfigError(
                f"sim.t_s = {self.t_s} does not divide sim.t_a = {self.t_a} "
                f"(t_a / t_s = {ratio:.6g}); choose t_s = t_a / n, e.g. sim.t_s={self.t_a / 50:g}."
            )
        if self.integrator not in INTEGRATORS:
            raise ConfigError(f"sim.integrator = {self.integrator!r} is unknown; choose one of {INTEGRATORS}.")
        if self.precision not in PRECISIONS:
            raise ConfigError(f"precision = {self.precision!r} is unknown; choose one of {tuple(PRECISIONS)}.")
        if self.backend not in BACKENDS:
            raise ConfigError(f"sim.backend = {self.backend!r} is unknown; choose one of {BACKENDS}.")
        for key, allowed in (("angle_of_attack", ANGLE_OF_ATTACK), ("heating", HEATING)):
            if getattr(self, key) not in allowed:
                raise ConfigError(f"sim.{key} = {getattr(self, key)!r} is unknown; choose one of {allowed}.")
        if not isinstance(self.num_threads, int) or self.num_threads < 1:
            raise ConfigError(f"sim.num_threads = {self.num_threads!r} must be an integer >= 1.")

    @property
    def steps_per_action(self) -> int:
        return int(round(self.t_a / self.t_s))

    @property
    def dtype(self) -> torch.dtype:
        return PRECISIONS[self.precision]

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None = None, **overrides: Any) -> SimConfig:
        data = dict(cfg or {})
        data.update(overrides)
        valid = {f.name for f in fields(cls)}
        for key in data:
            if key not in valid:
                raise ConfigError(unknown_key_message("sim", key, valid))
        return cls(**data)
