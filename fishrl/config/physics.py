"""The model's schemas (config groups `fish`, `sim`): Table 1's parameters and the integrator."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any

from fishrl.config.checks import _NON_NEGATIVE, _POSITIVE, MAX_STEPS_PER_ACTION, _finite
from fishrl.errors import ConfigError


@dataclass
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
            if isinstance(value, int):
                object.__setattr__(self, f.name, float(value))
            if not math.isfinite(value):
                raise ConfigError(f"fish.{f.name} = {value!r} must be finite.")
            rule = _FISH_RULES.get(f.name, _POSITIVE)
            bad = value <= 0 if rule == _POSITIVE else value < 0
            if rule is not None and bad:
                raise ConfigError(
                    f"fish.{f.name} = {float(value)!r} {rule} (Table 1 value: {f.default}). "
                    f"Set fish.{f.name} to a physical value."
                )

    def replace(self, **changes: Any) -> FishParams:
        return dataclasses.replace(self, **changes)


# Which fields must be positive (default), non-negative, or are free.
_FISH_RULES: dict[str, str | None] = {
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
# Not randomized (env.randomize): the geometry (renderer, link lengths), the supply voltage and the
# regularization are fixed properties of the set-up, not uncertain coefficients.
FIXED_PARAMS = ("l1", "l2", "l3", "V_max", "T0", "psi_dot_eps")

INTEGRATORS = ("rk4", "euler")
PRECISIONS = ("float32", "float64")
SIM_BACKENDS = ("auto", "numba", "eager")
ANGLE_OF_ATTACK = ("atan2", "atan")
HEATING = ("per_muscle", "pair_input")


@dataclass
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
            if not _finite(value) or not value > 0:
                raise ConfigError(f"sim.{key} = {value!r} must be a positive, finite number of seconds.")
        ratio = self.t_a / self.t_s
        if ratio > MAX_STEPS_PER_ACTION:
            raise ConfigError(
                f"sim.t_s = {self.t_s:g} gives {ratio:.3g} physics steps per action (sim.t_a = {self.t_a:g}); "
                f"at most {MAX_STEPS_PER_ACTION:,}: choose a larger sim.t_s (the model is stable at 0.01)."
            )
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
            raise ConfigError(
                f"sim.t_s = {self.t_s} does not divide sim.t_a = {self.t_a} "
                f"(t_a / t_s = {ratio:.6g}); choose t_s = t_a / n, e.g. sim.t_s={self.t_a / 50:g}."
            )
        if self.integrator not in INTEGRATORS:
            raise ConfigError(f"sim.integrator = {self.integrator!r} is unknown; choose one of {INTEGRATORS}.")
        if self.precision not in PRECISIONS:
            raise ConfigError(f"precision = {self.precision!r} is unknown; choose one of {PRECISIONS}.")
        if self.backend not in SIM_BACKENDS:
            raise ConfigError(f"sim.backend = {self.backend!r} is unknown; choose one of {SIM_BACKENDS}.")
        for key, allowed in (("angle_of_attack", ANGLE_OF_ATTACK), ("heating", HEATING)):
            if getattr(self, key) not in allowed:
                raise ConfigError(f"sim.{key} = {getattr(self, key)!r} is unknown; choose one of {allowed}.")
        if not isinstance(self.num_threads, int) or self.num_threads < 1:
            raise ConfigError(f"sim.num_threads = {self.num_threads!r} must be an integer >= 1.")

    @property
    def steps_per_action(self) -> int:
        return int(round(self.t_a / self.t_s))

    @property
    def dtype(self):
        """The torch dtype of `precision`."""
        import torch

        return {"float32": torch.float32, "float64": torch.float64}[self.precision]

    def replace(self, **changes: Any) -> SimConfig:
        return dataclasses.replace(self, **changes)
