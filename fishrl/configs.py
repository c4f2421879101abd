"""The typed config tree: every Hydra group's schema, and the three CLIs' top-level configs.

These dataclasses are registered in Hydra's ConfigStore (`register_configs`, run on import), so a
misspelt key or a value of the wrong type is refused while the config is composed; range and
cross-field checks live in each `__post_init__`, which `OmegaConf.to_object` runs. Both happen
before a run folder exists (`fishrl.cli.check_config`). The factories take the typed objects
(`make_core(fish: FishParams, ...)`).

No torch, numpy or TorchRL here: the CLIs import this module to answer `--help` and config errors
fast, and everything heavier imports it.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from omegaconf import MISSING, DictConfig, OmegaConf

from fishrl.errors import ConfigError, unknown_key_message

_POSITIVE = "must be > 0"
_NON_NEGATIVE = "must be >= 0"


def _require_numbers(key: str, values: Any, length: int | None = None, nonempty: bool = False) -> None:
    """Refuse `key` unless `values` (a number or nested lists of them) are finite numbers, with
    `length` entries where given, and at least one where `nonempty`."""
    flat = list(_flatten(values))
    if not all(_finite(v) for v in flat):
        raise ConfigError(f"{key} = {values!r} must hold finite numbers only.")
    if nonempty and not flat:
        raise ConfigError(f"{key} is empty; give at least one entry.")
    if length is not None and len(flat) != length:
        raise ConfigError(f"{key} = {list(values)} must have {length} entries.")


def _flatten(values: Any):
    if isinstance(values, (list, tuple)) or (hasattr(values, "__iter__") and not isinstance(values, (str, dict))):
        for v in values:
            yield from _flatten(v)
    else:
        yield values


def _require_poses(key: str, poses: Any) -> None:
    """A non-empty list of [x (cm), y (cm), theta (deg)] start poses, all finite."""
    if not poses:
        raise ConfigError(f"{key} is empty; give at least one start pose [x (cm), y (cm), theta (deg)].")
    for i, pose in enumerate(poses):
        _require_numbers(f"{key}[{i}]", pose, length=3)


MAX_STEPS_PER_ACTION = 100_000  # t_a / t_s beyond this is a hang, not a simulation (1e-9 s: 5e8 steps)
MAX_TORCH_THREADS = 1024  # libgomp aborts the process (not an error) far below 100,000 threads
MAX_SEED = 2**63 - 1  # torch's generator takes an int64


def _finite(value: float) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


# ============================================================================ fish, sim (physics)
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


# ============================================================================ task
@dataclass
class TargetOutputs:
    """y* = [theta*, omega*, alpha*, v*] (rad, rad/s, rad, cm/s); the SPEC's yaw targets."""

    omega: float = 0.0
    alpha: float = 0.0
    speed: float = 2.0


TASK_NAMES = ("yaw", "waypoints", "line")


@dataclass
class TaskConfig:
    """What every task shares: its name (which class), the termination rule and the targets."""

    name: str = MISSING
    threshold_deg: float = 10.0
    """Termination band |theta_e| <= threshold (deg)."""
    terminate_on_target: bool = True
    terminate_on_speed: bool = True
    targets: TargetOutputs = field(default_factory=TargetOutputs)

    kind = ""  # the name this schema serves

    def __post_init__(self) -> None:
        if self.name not in TASK_NAMES:
            raise ConfigError(
                f"task.name = {self.name!r} is unknown; choose one of {sorted(TASK_NAMES)} (task=yaw|waypoints|line)."
            )
        if self.name != self.kind:
            raise ConfigError(
                f"task.name = {self.name!r} but the task group holds {self.kind!r}; use task={self.name}."
            )
        if not (_finite(self.threshold_deg) and self.threshold_deg >= 0):
            raise ConfigError(f"task.threshold_deg = {self.threshold_deg!r} must be >= 0 deg.")
        for name in ("omega", "alpha", "speed"):
            _require_numbers(f"task.targets.{name}", getattr(self.targets, name))


@dataclass
class YawConfig(TaskConfig):
    """Yaw control (Section 6.1)."""

    name: str = "yaw"
    target_deg: float = 0.0
    """theta* (deg), the same for every fish unless `targets_deg` is set."""
    targets_deg: list[float] | None = None
    """Per-fish theta* (deg), cycled over the batch (evaluation grids); None: target_deg for all."""
    init_theta_deg: list[float] | None = None
    """Start headings (deg), cycled over the batch; None samples U[init_range_deg]."""
    init_range_deg: list[float] = field(default_factory=lambda: [-180.0, 180.0])
    retarget_prob: float = 0.0
    """Moving targets (training for path following): after every action step each fish draws a
    new theta* ~ U[init_range_deg] with this probability (mean 1/p steps between changes), from the
    env's seeded generator. 0: the target stays put for the whole episode (the paper)."""
    kind = "yaw"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (_finite(self.retarget_prob) and 0.0 <= self.retarget_prob <= 1.0):
            raise ConfigError(
                f"task.retarget_prob = {self.retarget_prob!r} must be a probability in [0, 1] (0: a fixed target)."
            )
        if self.retarget_prob and self.targets_deg:
            raise ConfigError("task.retarget_prob > 0 draws its own targets; leave task.targets_deg unset (null).")
        _require_numbers("task.target_deg", self.target_deg)
        for key in ("targets_deg", "init_theta_deg"):
            if getattr(self, key) is not None:
                _require_numbers(f"task.{key}", getattr(self, key), nonempty=True)
        _require_numbers("task.init_range_deg", self.init_range_deg, length=2)
        if self.init_range_deg[0] > self.init_range_deg[1]:
            raise ConfigError(
                f"task.init_range_deg = {list(self.init_range_deg)} must be [low, high] with low <= high."
            )


@dataclass
class WaypointsConfig(TaskConfig):
    """Waypoint following (Section 6.2, Fig 10A)."""

    name: str = "waypoints"
    waypoints: list[list[float]] = field(
        default_factory=lambda: [[16.0, 16.0], [-16.0, 16.0], [-16.0, -16.0], [16.0, -16.0]]
    )
    """(x, y) in cm, visited in order."""
    radius: float = 1.0
    """A waypoint counts as reached within this distance (cm)."""
    cyclic: bool = True
    init_pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """x (cm), y (cm), theta (deg)."""
    init_poses: list[list[float]] | None = None
    """Several start poses [x, y, theta (deg)], cycled over the batch (validation); None: init_pose."""
    terminate_on_target: bool = False
    terminate_on_speed: bool = False
    kind = "waypoints"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.waypoints or any(len(w) != 2 for w in self.waypoints):
            raise ConfigError(f"task.waypoints = {self.waypoints} must be a non-empty list of [x, y] in cm.")
        if not self.radius > 0:
            raise ConfigError(f"task.radius = {self.radius} must be > 0 cm.")
        for pose in [self.init_pose, *(self.init_poses or [])]:
            if len(pose) != 3:
                raise ConfigError(f"task start pose {list(pose)} must be [x (cm), y (cm), theta (deg)].")
        _require_numbers("task.waypoints", self.waypoints)
        _require_numbers("task.init_pose", self.init_pose, length=3)
        if self.init_poses is not None:
            _require_poses("task.init_poses", self.init_poses)
        if not _finite(self.radius):
            raise ConfigError(f"task.radius = {self.radius} must be a finite number of cm.")


@dataclass
class LineConfig(TaskConfig):
    """Line following (Section 6.2, Fig 10B, Eq 23)."""

    name: str = "line"
    g: list[float] = field(default_factory=lambda: [0.0, 1.0, 0.0])
    """[g1, g2, g3]: the line g1 x + g2 y + g3 = 0 (default: the x axis, followed towards +x)."""
    gain_deg_per_cm: float = 2.0
    cte_clip: float = 10.0
    """|CTE| saturation (cm)."""
    correction_sign: float = -1.0
    init_poses: list[list[float]] = field(
        default_factory=lambda: [[0.0, 10.0, 0.0], [0.0, -10.0, 0.0], [0.0, 5.0, -90.0], [0.0, -5.0, 135.0]]
    )
    """[x (cm), y (cm), theta (deg)] cycled over the batch."""
    terminate_on_target: bool = False
    terminate_on_speed: bool = False
    kind = "line"

    def __post_init__(self) -> None:
        super().__post_init__()
        _require_numbers("task.g", self.g, length=3)
        if math.hypot(self.g[0], self.g[1]) == 0:
            raise ConfigError(f"task.g = {self.g} must be [g1, g2, g3] with (g1, g2) != (0, 0).")
        _require_poses("task.init_poses", self.init_poses)
        for key in ("gain_deg_per_cm", "cte_clip", "correction_sign"):
            _require_numbers(f"task.{key}", getattr(self, key))


TASK_SCHEMAS: dict[str, type[TaskConfig]] = {"yaw": YawConfig, "waypoints": WaypointsConfig, "line": LineConfig}


# ============================================================================ reward, obs, env
EFFORT_ON = ("voltages", "inputs")


@dataclass
class RewardConfig:
    """Eq 22's weights (config group `reward`)."""

    eta: float = 1.212e-7
    """Scaling factor eta (Table 1)."""
    Q: list[float] = field(default_factory=lambda: [2.0, 0.05, 2000.0, 0.01])
    """diag(Q) over [theta, omega, alpha, v_total]."""
    R: list[float] = field(default_factory=lambda: [0.001, 0.0, 0.001, 0.0])
    """diag(R) over the voltages [V1..V4] (4 entries) or the inputs [u1, u2] (2 entries)."""
    effort_on: str = "voltages"
    heading_abs: float = 0.0
    """Weight of an added -eta * heading_abs * abs(theta_e) (rad) in the heading term; 0: Eq 22 as
    printed. Beyond the paper: near the target theta_e^2 vanishes (3 deg: 0.003 rad^2), so the
    quadratic term barely pays for the last degrees; abs(theta_e) pays for them at a constant rate."""

    def __post_init__(self) -> None:
        if self.effort_on not in EFFORT_ON:
            raise ConfigError(f"reward.effort_on = {self.effort_on!r} is unknown; choose one of {EFFORT_ON}.")
        if len(self.Q) != 4:
            raise ConfigError(
                f"reward.Q has {len(self.Q)} entries {list(self.Q)}; it needs 4: [theta, omega, alpha, v_total]."
            )
        want = 4 if self.effort_on == "voltages" else 2
        if len(self.R) != want:
            raise ConfigError(
                f"reward.R has {len(self.R)} entries {list(self.R)} but reward.effort_on = {self.effort_on!r} "
                f"needs {want} ([V1, V2, V3, V4] or [u1, u2]); e.g. reward=paper_inputs."
            )
        if not (_finite(self.heading_abs) and self.heading_abs >= 0):
            raise ConfigError(f"reward.heading_abs = {self.heading_abs!r} must be a finite number >= 0 (0: Eq 22).")
        if not all(_finite(v) for v in [self.eta, *self.Q, *self.R]):
            raise ConfigError(
                f"reward: eta = {self.eta}, Q = {list(self.Q)} and R = {list(self.R)} must be finite numbers."
            )
        if any(q < 0 for q in [*self.Q, *self.R]) or not self.eta > 0:
            raise ConfigError(f"reward: eta = {self.eta} must be > 0 and Q = {list(self.Q)}, R = {list(self.R)} >= 0.")


@dataclass
class BodyShape:
    """Half-widths (cm) at the centreline stations from tail tip to head tip, and the caps."""

    tail_tip: float = 0.15
    tail_mid: float = 0.45
    tail_joint: float = 1.2
    body_mid: float = 1.9
    head_joint: float = 2.1
    head_mid: float = 1.8
    head_tip: float = 1.1
    nose: float = 0.9
    """How far the nose extends past the head tip (cm)."""
    tail_fin: float = 0.6
    """How far the tail fin extends past the tail tip (cm)."""
    points: int = 96
    """Outline points sampled from the spline (polygon vertices)."""

    @property
    def widths(self) -> tuple[float, ...]:
        return (
            self.tail_tip,
            self.tail_mid,
            self.tail_joint,
            self.body_mid,
            self.head_joint,
            self.head_mid,
            self.head_tip,
        )

    def __hash__(self) -> int:  # the outline caches its spline per shape
        return hash(tuple(getattr(self, f.name) for f in fields(self)))


FILLERS = ("numba", "opencv")


@dataclass
class RenderConfig:
    """Image parameters (Table 1) and the outline (config group `obs`, key `render`)."""

    size: int = 128
    """p = q, image side (pixels)."""
    rho: float = 5.0
    """Pixels per cm."""
    filler: str = "numba"
    """Polygon filler: 'numba' (scanline, exact mirror symmetry) or 'opencv' (cv2.fillPoly)."""
    parallel_min_batch: int = 256
    """Fill images on all numba threads from this batch size on."""
    shape: BodyShape = field(default_factory=BodyShape)

    def __post_init__(self) -> None:
        if not isinstance(self.size, int) or self.size < 16:
            raise ConfigError(f"render.size = {self.size!r} must be an integer >= 16 pixels.")
        if not (_finite(self.rho) and self.rho > 0):
            raise ConfigError(f"obs.rho = {self.rho!r} must be a finite number > 0 pixels per cm.")
        for f in fields(self.shape):
            value = getattr(self.shape, f.name)
            if f.name == "points":
                if not isinstance(value, int) or value < 8:
                    raise ConfigError(f"obs.shape.points = {value!r} must be an integer >= 8 outline points.")
            elif not (_finite(value) and value >= 0):
                raise ConfigError(f"obs.shape.{f.name} = {value!r} must be a finite number >= 0 cm.")
        if self.filler not in FILLERS:
            raise ConfigError(f"render.filler = {self.filler!r} is unknown; choose one of {FILLERS}.")


OBS_MODES = ("pixels", "state")
OBS_KEYS = OBS_MODES + tuple(f"{m}+temperatures" for m in OBS_MODES)
"""What a checkpoint records of its observation: the mode, and whether the temperatures were in it."""
OBS_KEYS_HINT = "choose pixels or state (or pixels+temperatures, state+temperatures)"


def obs_of(key: str, name: str = "obs_mode") -> dict:
    """The `obs` group that gives the observation `key` names ('state', 'pixels+temperatures', ...);
    an unknown key is refused under the `name` the user gave it."""
    if key not in OBS_KEYS:
        raise ConfigError(f"{name} = {key!r} is unknown; {OBS_KEYS_HINT}.")
    mode, _, extra = key.partition("+")
    return {"mode": mode, "temperatures": extra == "temperatures"}


VECTOR_FIELDS = ("theta_error", "vx", "vy", "omega", "omega_target", "speed_target", "alpha_target")
STATE_EXTRA_FIELDS = ("psi1", "psi1_dot", "psi2", "psi2_dot")
TEMPERATURE_FIELDS = ("dT1", "dT2", "dT3", "dT4")
TEMPERATURE_SCALE = 50.0
"""degC per observed unit: the muscles run 0-80 degC above ambient, the other inputs are O(1)."""


@dataclass
class ObsConfig:
    """What the agent sees (config group `obs`)."""

    mode: str = "pixels"
    """'pixels' (image + vector, the paper) or 'state' (the image replaced by psi1, psi1_dot,
    psi2, psi2_dot: ablations and fast training)."""
    size: int = 128
    rho: float = 5.0
    filler: str = "numba"
    shape: BodyShape = field(default_factory=BodyShape)
    temperatures: bool = False
    """Append the four muscles' temperatures above ambient (dT1..dT4, in units of 50 degC) to the
    vector: the hidden state that decides what the next voltage does (beyond the paper, which
    observes only the image and the task vector)."""

    def __post_init__(self) -> None:
        if self.mode not in OBS_MODES:
            raise ConfigError(f"obs.mode = {self.mode!r} is unknown; choose one of {OBS_MODES} (obs=pixels|state).")
        self.render  # noqa: B018 - validates size, rho and filler now, not when the renderer is built

    @property
    def key(self) -> str:
        """The observation's name in a checkpoint and in evaluation (`OBS_KEYS`)."""
        return self.mode + ("+temperatures" if self.temperatures else "")

    @property
    def render(self) -> RenderConfig:
        return RenderConfig(size=self.size, rho=self.rho, filler=self.filler, shape=self.shape)

    @property
    def vector_fields(self) -> tuple[str, ...]:
        extra = (STATE_EXTRA_FIELDS if self.mode == "state" else ()) + (TEMPERATURE_FIELDS if self.temperatures else ())
        return VECTOR_FIELDS + extra


@dataclass
class EnvConfig:
    """Batching and episode length (config group `env`)."""

    num_envs: int = 1
    t_total: float = 300.0
    """Episode length (s); truncation after t_total / t_a action steps."""
    seed: int = 0
    randomize: dict[str, list[float]] = field(default_factory=dict)
    """Domain randomization: {fish parameter: [low, high]} factors of the fish group's value, drawn
    log-uniformly per fish at every reset (fishrl/envs/randomization.py; env=randomized). {}: off."""

    def __post_init__(self) -> None:
        if not isinstance(self.num_envs, int) or self.num_envs < 1:
            raise ConfigError(f"env.num_envs = {self.num_envs!r} must be an integer >= 1.")
        if not (_finite(self.t_total) and self.t_total > 0):
            raise ConfigError(f"env.t_total = {self.t_total!r} must be a finite number of seconds > 0.")
        for name, bounds in self.randomize.items():
            if name not in PARAM_NAMES or name in FIXED_PARAMS:
                allowed = [n for n in PARAM_NAMES if n not in FIXED_PARAMS]
                raise ConfigError(
                    f"env.randomize.{name} is not a parameter that can be randomized; choose from {allowed}"
                )
            ok = len(bounds) == 2 and all(_finite(b) for b in bounds) and 0 < bounds[0] <= bounds[1]
            if not ok:
                raise ConfigError(
                    f"env.randomize.{name} = {list(bounds)} must be [low, high] factors with 0 < low <= high, "
                    f"e.g. env.randomize.{name}=[0.5,2.0]."
                )


# ============================================================================ agent
CRITIC_INPUTS = ("state", "observation")
ALGORITHMS = ("ddpg", "td3", "sac")
NOISE_PROCESSES = ("ou", "gaussian")
LOSS_FUNCTIONS = ("l1", "l2", "smooth_l1")  # TorchRL's distance_loss


@dataclass
class ActorConfig:
    conv_channels: int = 8
    """Filters of the 8x8 convolution."""
    kernel: int = 8
    stride: int = 2
    pool: int = 4
    """Max-pooling window after the convolution."""
    hidden: list[int] = field(default_factory=lambda: [300, 400])


@dataclass
class CriticConfig:
    hidden: list[int] = field(default_factory=lambda: [300, 400])
    input: str = "state"
    """'state' (privileged physical state, default) or 'observation' (the actor's vector)."""


@dataclass
class ExplorationConfig:
    """Noise on the deterministic actor's action, in volts (DDPG, TD3; SAC samples its own policy)."""

    process: str = "ou"
    """'ou' (Ornstein-Uhlenbeck, TorchRL's OrnsteinUhlenbeckProcessModule: the paper's) or
    'gaussian' (independent per step, TorchRL's AdditiveGaussianModule: TD3's)."""
    variance: float = 0.8
    """sigma^2 of the noise (Table 1's 'actor noise variance', V^2): sigma = sqrt(variance)."""
    theta: float = 0.15
    """Mean attraction per unit time."""
    dt: float = 1.0
    """OU time step per action step (1: sigma is the per-step standard deviation)."""
    eps_init: float = 1.0
    eps_end: float = 1.0
    """Noise scale annealed linearly from eps_init to eps_end over annealing_frames (1.0: none)."""
    annealing_frames: int = 1


@dataclass
class TD3Config:
    """TD3's own settings (agent=td3; TorchRL's TD3Loss). Noise in volts: TorchRL's defaults
    (0.2 and 0.5 of a +-1 action) scaled to +-V_max = 25 V."""

    policy_noise: float = 5.0
    """Standard deviation of the noise on the target policy's action (target policy smoothing)."""
    noise_clip: float = 12.5
    """That noise is clipped to +-noise_clip."""
    policy_delay: int = 2
    """The actor and the targets are updated every policy_delay critic updates."""


@dataclass
class SACConfig:
    """SAC's own settings (agent=sac; TorchRL's SACLoss, the v2 loss without a value network)."""

    alpha_init: float = 1.0
    """Initial entropy coefficient."""
    fixed_alpha: bool = False
    """Keep alpha at alpha_init instead of tuning it to the target entropy."""
    target_entropy: float | None = None
    """Target entropy (nats, of the action in volts); None: TorchRL's 'auto', -dim(action) = -2."""
    lr_alpha: float = 3.0e-4


@dataclass
class AgentConfig:
    """Hyper-parameters (Table 1) and networks (config group `agent`)."""

    algorithm: str = "ddpg"
    """'ddpg' (the paper's), 'td3' or 'sac': which TorchRL loss (config group agent=ddpg|td3|sac)."""
    actor: ActorConfig = field(default_factory=ActorConfig)
    critic: CriticConfig = field(default_factory=CriticConfig)
    exploration: ExplorationConfig = field(default_factory=ExplorationConfig)
    gamma: float = 0.99
    tau: float = 0.001
    """Target smoothing factor zeta (SoftUpdate tau)."""
    lr_actor: float = 1.0e-4
    lr_critic: float = 1.0e-3
    lr_end: float = 1.0
    """The actor's and critic's learning rates at the end of `lr_annealing_frames`, as a share of
    lr_actor and lr_critic: they fall linearly from 1 to it (1.0: constant, the paper's)."""
    lr_annealing_frames: int = 1_000_000
    batch_size: int = 128
    utd_ratio: float = 1.0
    """Gradient updates per collected env step (the paper: one per action step)."""
    loss_function: str = "l2"
    reward_scale: float = 1.0
    """Multiplies rewards inside the loss only (the logged reward is Eq 22 as is)."""
    weight_decay: float = 0.0
    compile: bool = False
    """torch.compile the whole update into one graph (~5x updates/s for 64 x 64 nets, ~30 s to compile)."""
    td3: TD3Config = field(default_factory=TD3Config)
    sac: SACConfig = field(default_factory=SACConfig)

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise ConfigError(
                f"agent.algorithm = {self.algorithm!r} is unknown; choose one of {ALGORITHMS} (agent=...)"
            )
        if self.critic.input not in CRITIC_INPUTS:
            raise ConfigError(f"agent.critic.input = {self.critic.input!r} is unknown; choose one of {CRITIC_INPUTS}.")
        for key in ("lr_actor", "lr_critic", "tau", "batch_size", "reward_scale", "utd_ratio"):
            value = getattr(self, key)
            if not (_finite(value) and value > 0):
                raise ConfigError(f"agent.{key} = {value!r} must be a finite number > 0.")
        for key in ("lr_actor", "lr_critic"):
            if getattr(self, key) > 1:
                raise ConfigError(
                    f"agent.{key} = {getattr(self, key)!r} must be <= 1 (Adam's step size; the paper's is 1e-4)."
                )
        for net in ("actor", "critic"):
            hidden = getattr(self, net).hidden
            if not all(isinstance(h, int) and h >= 1 for h in hidden):
                raise ConfigError(f"agent.{net}.hidden = {list(hidden)} must be layer sizes, integers >= 1.")
        for key in ("conv_channels", "kernel", "stride", "pool"):
            value = getattr(self.actor, key)
            if not isinstance(value, int) or value < 1:
                raise ConfigError(f"agent.actor.{key} = {value!r} must be an integer >= 1.")
        if not self.tau <= 1:
            raise ConfigError(f"agent.tau = {self.tau} must be in (0, 1] (the share of the online network per update).")
        if not 0 < self.gamma <= 1:
            raise ConfigError(f"agent.gamma = {self.gamma} must be in (0, 1].")
        if not (_finite(self.lr_end) and 0 <= self.lr_end <= 1):
            raise ConfigError(f"agent.lr_end = {self.lr_end!r} must be in [0, 1] (the learning rates' final share).")
        if self.lr_annealing_frames < 1:
            raise ConfigError(f"agent.lr_annealing_frames = {self.lr_annealing_frames} must be >= 1.")
        if not (_finite(self.weight_decay) and self.weight_decay >= 0):
            raise ConfigError(f"agent.weight_decay = {self.weight_decay!r} must be a finite number >= 0.")
        if self.loss_function not in LOSS_FUNCTIONS:
            raise ConfigError(
                f"agent.loss_function = {self.loss_function!r} is unknown; choose one of {LOSS_FUNCTIONS}."
            )
        ex = self.exploration
        for key in ("variance", "theta", "dt", "eps_init", "eps_end"):
            value = getattr(ex, key)
            if not (_finite(value) and value >= 0):
                raise ConfigError(f"agent.exploration.{key} = {value!r} must be a finite number >= 0.")
        if ex.annealing_frames < 1:
            raise ConfigError(f"agent.exploration.annealing_frames = {ex.annealing_frames} must be >= 1.")
        if ex.process not in NOISE_PROCESSES:
            raise ConfigError(f"agent.exploration.process = {ex.process!r} is unknown; choose one of {NOISE_PROCESSES}")
        if ex.process == "gaussian" and ex.eps_end > ex.eps_init:
            raise ConfigError(
                f"agent.exploration.eps_end = {ex.eps_end} > eps_init = {ex.eps_init}: Gaussian noise can only "
                "anneal downwards (TorchRL's AdditiveGaussianModule); lower eps_end."
            )
        td3 = self.td3
        for key in ("policy_noise", "noise_clip"):
            if not (_finite(getattr(td3, key)) and getattr(td3, key) >= 0):
                raise ConfigError(f"agent.td3.{key} = {getattr(td3, key)!r} must be a finite number >= 0 (volts).")
        if td3.policy_delay < 1:
            raise ConfigError(f"agent.td3.policy_delay = {td3.policy_delay} must be >= 1.")
        sac = self.sac
        for key in ("alpha_init", "lr_alpha"):
            if not (_finite(getattr(sac, key)) and getattr(sac, key) > 0):
                raise ConfigError(f"agent.sac.{key} = {getattr(sac, key)!r} must be a finite number > 0.")
        if sac.target_entropy is not None and not _finite(sac.target_entropy):
            raise ConfigError(f"agent.sac.target_entropy = {sac.target_entropy!r} must be finite, or null for 'auto'.")


# ============================================================================ training loop
STORAGES = ("memory", "memmap")
LOGGER_BACKENDS = ("csv", "tensorboard", "mlflow", "wandb", "none")
WANDB_MODES = ("offline", "online", "disabled")


@dataclass
class CollectorConfig:
    frames_per_batch: int = 64
    """Env frames per collector iteration (a multiple of env.num_envs)."""
    total_frames: int = 100_000
    init_random_frames: int = 1_000
    """Uniformly random actions before learning starts (and no updates until then)."""
    total_episodes: int | None = None
    """Also stop once this many episodes have ended (the paper: 5000); None: frames only."""

    def __post_init__(self) -> None:
        if self.frames_per_batch < 1 or self.total_frames < 1:
            raise ConfigError("collector.frames_per_batch and collector.total_frames must be >= 1.")
        if self.init_random_frames < 0 or (self.total_episodes is not None and self.total_episodes < 1):
            raise ConfigError(
                f"collector.init_random_frames = {self.init_random_frames} must be >= 0 and collector.total_episodes = "
                f"{self.total_episodes} >= 1 (or null)."
            )

    def check_fits(self, num_envs: int) -> None:
        """A batch must hold whole steps of the batched env."""
        if self.frames_per_batch % num_envs:
            raise ConfigError(
                f"collector.frames_per_batch = {self.frames_per_batch} is not a multiple of env.num_envs = {num_envs}."
            )


@dataclass
class BufferConfig:
    size: int = 1_000_000
    storage: str = "memory"
    """'memory' (LazyTensorStorage) or 'memmap' (LazyMemmapStorage on disk, for image buffers
    larger than RAM: 32.8 KB per pixel transition, so 1,000,000 need ~33 GB)."""
    scratch_dir: str | None = None
    """Where memmap storage lives (default: <run_dir>/buffer)."""
    checkpoint: bool = True
    """Save the buffer's contents with each training checkpoint (memory storage only; memmap
    storage is already on disk). False: a resumed run refills it from scratch."""

    def __post_init__(self) -> None:
        if self.storage not in STORAGES:
            raise ConfigError(f"buffer.storage = {self.storage!r} is unknown; choose one of {STORAGES}.")
        if self.size < 1:
            raise ConfigError(f"buffer.size = {self.size} must be >= 1.")


@dataclass
class LoggerConfig:
    backend: str = "csv"
    project: str = "fishrl"
    interval_frames: int = 1000
    """Log every this many env frames."""
    plot_interval_s: float = 60.0
    """Redraw learning_curve.png at a logged row at most this often (s of wall time), and always at
    the end: matplotlib takes ~1 s a drawing, which a row every few frames would spend again and
    again (a debug run spent 80 % of its time drawing). 0: at every row."""
    mlflow_uri: str | None = None
    """MLflow tracking URI; default: one SQLite store, outputs/mlflow.db under the working directory,
    for every run and sweep started there (runs named <experiment>_seed<seed>, tagged with both)."""
    wandb_mode: str = "offline"

    def __post_init__(self) -> None:
        if self.interval_frames < 1:
            raise ConfigError(f"logger.interval_frames = {self.interval_frames} must be >= 1 env frames.")
        if not (_finite(self.plot_interval_s) and self.plot_interval_s >= 0):
            raise ConfigError(f"logger.plot_interval_s = {self.plot_interval_s!r} must be a finite number >= 0 (s).")
        if self.backend not in LOGGER_BACKENDS:
            raise ConfigError(f"logger.backend = {self.backend!r} is unknown; choose one of {LOGGER_BACKENDS}.")
        if self.wandb_mode not in WANDB_MODES:
            raise ConfigError(f"logger.wandb_mode = {self.wandb_mode!r} is unknown; choose one of {WANDB_MODES}.")


@dataclass
class CheckpointConfig:
    interval_frames: int = 10_000
    """Write policy.pt and training_state.pt every this many env frames (and at the end)."""

    def __post_init__(self) -> None:
        if self.interval_frames < 1:
            raise ConfigError(f"checkpoint.interval_frames = {self.interval_frames} must be >= 1 env frames.")


@dataclass
class DistillConfig:
    """Privileged-teacher distillation (config group `distill`, fishrl/distill.py): with `teacher`
    set, `fishrl-train` trains the actor by DAgger on a shipped obs=state policy's actions instead
    of by `agent.algorithm` (the fast pixel route; docs/reproduction.md, "A pixel policy in minutes")."""

    teacher: str | None = None
    """An obs=state policy checkpoint (policy_best.pt) whose actions label every visited step;
    None: reinforcement learning (agent.algorithm)."""
    iterations: int = 10
    """DAgger rounds: collect, relabel, aggregate, fit, validate (each validates and checkpoints)."""
    frames_per_iteration: int = 8192
    """Env frames collected per round (over env.num_envs fish)."""
    updates_per_iteration: int = 1000
    """Adam steps per round on draws from everything aggregated so far."""
    batch_size: int = 128
    lr: float = 1.0e-3
    beta_start: float = 1.0
    """Probability that a step's action is the teacher's in round 0 (DAgger's beta; 1: round 0 is
    plain behaviour cloning); the student acts otherwise."""
    beta_decay: float = 0.5
    """beta is multiplied by this after every round (0: the student alone from round 1)."""
    action_noise: float = 0.0
    """Std (V) of Gaussian noise on every executed action, so the data also covers small
    recoveries (DART); the labels stay the teacher's noise-free actions."""
    dataset_size: int = 200_000
    """Frames kept (the oldest rounds are dropped first): ~16 KB each with 128 x 128 images."""

    def __post_init__(self) -> None:
        for key in ("iterations", "frames_per_iteration", "updates_per_iteration", "batch_size", "dataset_size"):
            value = getattr(self, key)
            if not (isinstance(value, int) and value >= 1):
                raise ConfigError(f"distill.{key} = {value!r} must be an integer >= 1.")
        if not (_finite(self.lr) and self.lr > 0):
            raise ConfigError(f"distill.lr = {self.lr!r} must be a finite number > 0.")
        for key in ("beta_start", "beta_decay"):
            value = getattr(self, key)
            if not (_finite(value) and 0.0 <= value <= 1.0):
                raise ConfigError(f"distill.{key} = {value!r} must be in [0, 1].")
        if not (_finite(self.action_noise) and self.action_noise >= 0):
            raise ConfigError(f"distill.action_noise = {self.action_noise!r} must be a finite number >= 0 (V).")
        if self.dataset_size < self.frames_per_iteration:
            raise ConfigError(
                f"distill.dataset_size = {self.dataset_size} is smaller than one round "
                f"(distill.frames_per_iteration = {self.frames_per_iteration}): raise it."
            )
        if self.teacher is not None and not Path(self.teacher).is_file():
            raise ConfigError(
                f"distill.teacher = {self.teacher!r} is not a file; give an obs=state policy checkpoint, e.g. "
                "docs/runs/yaw_hold_l1_stronger_seed0/checkpoints/policy_best.pt."
            )


VALIDATION_SUITES = ("yaw_grid", "paths", "agent")
VALIDATION_SCORES = ("mean_abs_error", "hold")


@dataclass
class ValidationConfig:
    """A deterministic suite with the current actor during training (a yaw grid, or with
    `suite=paths` a waypoint square and line starts): eval/* metrics, and the best policy so far
    (`validation_score`: the lowest average abs(theta_e), or the most waypoints then the tightest
    line) kept as checkpoints/policy_best.pt (DDPG's policy can get worse late in a run; policy.pt
    stays the last one)."""

    interval_frames: int = 0
    """Every this many env frames once updates have begun; 0: never."""
    step_deg: float = 10.0
    offset_deg: float = 5.0
    """Shift of the grid. 5 puts its targets (-175, ..., 175) between the test grid's (-170, ...,
    180; fishrl-eval eval=yaw_grid), so choosing the best policy never looks at the test targets."""
    duration_s: float = 60.0
    score: str = "mean_abs_error"
    """How the yaw grid ranks policies (`validation_score`): `mean_abs_error`, abs(theta_e) averaged
    over targets and the whole run (reach and hold in one number, dominated by the turn), or
    `hold`, the largest abs(theta_e) in each target's last 30 s averaged over targets (what the
    paper's "within +-5 deg" asks of a held heading)."""
    suite: str = "yaw_grid"
    """What "best" means: `yaw_grid` (the grid above: reach and hold) or `paths` (a waypoint square
    and line starts that differ from fishrl-eval's, `validation_score`: waypoints visited in
    order plus line convergence), for policies trained to follow paths, or `agent` (both: the
    grid's hold and the paths' visits and line, each scored in [0, 1] and summed), for one policy
    that turns, holds and follows paths (experiment=agent)."""
    waypoints: list[list[float]] = field(default_factory=lambda: [[22.6, 0.0], [0.0, 22.6], [-22.6, 0.0], [0.0, -22.6]])
    """`paths`: the validation square (the test's, turned 45 deg)."""
    waypoint_starts: list[list[float]] = field(
        default_factory=lambda: [[0.0, 0.0, 90.0], [0.0, 0.0, -135.0], [5.0, -5.0, 0.0], [-5.0, 5.0, 180.0]]
    )
    """`paths`: start poses [x, y, theta (deg)] for the square, one fish each (a visit within 1 cm
    is hit or miss; several starts make the score less so). The test starts at the origin, heading 0."""
    waypoints_duration_s: float = 600.0
    line_poses: list[list[float]] = field(
        default_factory=lambda: [[0.0, 7.0, 45.0], [0.0, -7.0, -45.0], [0.0, 4.0, 180.0], [0.0, -8.0, -90.0]]
    )
    """`paths`: start poses [x, y, theta (deg)] on the x-axis line (the test's are other poses)."""
    line_duration_s: float = 300.0

    def __post_init__(self) -> None:
        if self.interval_frames < 0 or not self.step_deg > 0 or not self.duration_s > 0:
            raise ConfigError(
                "validation.interval_frames must be >= 0 (0: off), validation.step_deg and validation.duration_s > 0."
            )
        if self.suite not in VALIDATION_SUITES:
            raise ConfigError(f"validation.suite = {self.suite!r}; choose one of {list(VALIDATION_SUITES)}.")
        if self.score not in VALIDATION_SCORES:
            raise ConfigError(f"validation.score = {self.score!r}; choose one of {list(VALIDATION_SCORES)}.")
        if not (self.waypoints_duration_s > 0 and self.line_duration_s > 0):
            raise ConfigError("validation.waypoints_duration_s and validation.line_duration_s must be > 0 s.")
        for key in ("offset_deg", "step_deg", "duration_s", "waypoints_duration_s", "line_duration_s"):
            _require_numbers(f"validation.{key}", getattr(self, key))
        if self.suite in ("paths", "agent"):
            if not self.waypoints or any(len(w) != 2 for w in self.waypoints):
                raise ConfigError(f"validation.waypoints = {self.waypoints} must be a non-empty list of [x, y] in cm.")
            _require_numbers("validation.waypoints", self.waypoints)
            _require_poses("validation.waypoint_starts", self.waypoint_starts)
            _require_poses("validation.line_poses", self.line_poses)


DEVICES = ("cpu", "cuda", "auto")


def resolve_device(name: str) -> str:
    """`auto` -> cuda when torch sees a GPU, else cpu; `cuda` without one is refused."""
    import torch

    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device = {name!r} but torch sees no CUDA GPU here; use device=cpu or device=auto.")
    return name


@dataclass
class TrainConfig:
    """`fishrl-train` (conf/train.yaml): every group, and the run's own settings."""

    fish: FishParams = field(default_factory=FishParams)
    sim: SimConfig = field(default_factory=SimConfig)
    task: Any = MISSING
    """One of TASK_SCHEMAS; conf/task/<name>.yaml names its schema."""
    reward: RewardConfig = field(default_factory=RewardConfig)
    obs: ObsConfig = field(default_factory=ObsConfig)
    env: EnvConfig = field(default_factory=EnvConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    collector: CollectorConfig = field(default_factory=CollectorConfig)
    buffer: BufferConfig = field(default_factory=BufferConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    checkpoint: CheckpointConfig = field(default_factory=CheckpointConfig)
    validation: ValidationConfig = field(default_factory=ValidationConfig)
    distill: DistillConfig = field(default_factory=DistillConfig)
    name: str = "fishrl"
    """Experiment name in the trackers."""
    seed: int = 0
    torch_threads: int = 1
    """On 2-core machines one thread per process is often several times faster."""
    skip_completed: bool = True
    """A multirun job whose status.json says complete is not run again."""
    progress_bar: bool = True
    resume: str | None = None
    """auto (latest good checkpoint in the run folder) | a run directory | a training_state.pt."""
    device: str = "cpu"
    """Where the networks, the replay buffer and the update run: cpu | cuda | auto (cuda when
    present). The physics and rendering stay on the CPU; images cross as uint8."""

    def __post_init__(self) -> None:
        if self.device not in DEVICES and not self.device.startswith("cuda:"):
            raise ConfigError(f"device = {self.device!r} is unknown; choose one of {DEVICES} (or cuda:N).")
        if self.device.startswith("cuda"):
            resolve_device(self.device)  # refused now, not after the run folder exists
        if not isinstance(self.task, TaskConfig):
            raise ConfigError(f"task = {self.task!r} must be a task config; choose task=yaw|waypoints|line.")
        if not 1 <= self.torch_threads <= MAX_TORCH_THREADS:
            raise ConfigError(f"torch_threads = {self.torch_threads!r} must be an integer in [1, {MAX_TORCH_THREADS}].")
        if self.seed < 0:
            raise ConfigError(f"seed = {self.seed} must be >= 0 (torch and numpy seeds are unsigned).")
        if self.seed > MAX_SEED:
            raise ConfigError(f"seed = {self.seed} must be <= {MAX_SEED} (torch's generator takes an int64).")
        if self.buffer.size < self.agent.batch_size:
            raise ConfigError(
                f"buffer.size = {self.buffer.size} is smaller than agent.batch_size = {self.agent.batch_size}: "
                "no update could ever run. Make the buffer larger."
            )
        self.collector.check_fits(self.env.num_envs)
        if not self.validation.step_deg >= MIN_GRID_STEP_DEG:
            raise ConfigError(
                f"validation.step_deg = {self.validation.step_deg:g} gives {360 / self.validation.step_deg:.3g} "
                f"targets, one fish each; at least {MIN_GRID_STEP_DEG} deg (3,600 targets)."
            )
        check_memory(train_memory_bytes(self), "fishrl-train")


MAX_EVAL_S = 86_400.0  # an evaluation is recorded step by step in RAM: a day of swimming is plenty
MIN_GRID_STEP_DEG = 0.1  # a grid finer than this (3,600 fish) is a typo: 1e-7 deg asked for 26.8 GiB


def train_memory_bytes(cfg: TrainConfig) -> dict[str, int]:
    """What a run holds in RAM at most, by its largest parts (bytes): the replay buffer (memory storage,
    filled to min(size, total_frames) transitions; a pixel transition holds its image and the next),
    one collected batch, and the env's images (the frame, the previous mask and the overlay per fish)."""
    pixels = cfg.obs.mode == "pixels"
    image = cfg.obs.size**2 if pixels else 0
    transition = 2 * image + 2 * 4 * 32  # uint8 images, float32 vectors and the privileged state
    frame = transition + 4 * 32  # a collected frame also carries its info entries
    held = min(cfg.buffer.size, cfg.collector.total_frames)
    if cfg.distill.teacher is not None:  # no replay buffer: the aggregate of labelled frames instead
        d = cfg.distill
        kept = min(d.dataset_size, d.iterations * d.frames_per_iteration)
        return {
            "distillation data (distill.dataset_size)": kept * (image + 4 * 32),
            "collected round (distill.frames_per_iteration)": d.frames_per_iteration * (image + 4 * 32),
            "env images (env.num_envs x obs.size^2)": cfg.env.num_envs * 4 * image,
        }
    return {
        "replay buffer (buffer.size)": held * transition if cfg.buffer.storage == "memory" else 0,
        "collected batch (collector.frames_per_batch)": cfg.collector.frames_per_batch * frame,
        "env images (env.num_envs x obs.size^2)": cfg.env.num_envs * 4 * image,
    }


def check_memory(parts: dict[str, int], command: str) -> None:
    """Refuse a run whose estimate exceeds this machine's physical memory, with the figures (as the
    disk is checked before a write), instead of failing in the allocator after the run folder exists."""
    import os

    try:
        ram = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # not a POSIX system: nothing to compare with
        return
    total = sum(parts.values())
    if total > ram:
        largest = max(parts, key=parts.get)
        raise ConfigError(
            f"{command} would need ~{total / 2**30:.1f} GiB of RAM, more than this machine's {ram / 2**30:.1f} GiB "
            f"(the largest part: {largest}, ~{parts[largest] / 2**30:.1f} GiB). Make {largest.split('(')[-1][:-1]} "
            "smaller" + (" or use buffer=memmap (on disk)." if largest.startswith("replay") else ".")
        )


# ============================================================================ evaluation
EVAL_SUITES = ("yaw_grid", "yaw_manoeuvre", "waypoints", "line", "robustness")


@dataclass
class SuiteConfig:
    """What every evaluation suite shares."""

    suite: str = MISSING
    duration_s: float = 60.0

    kind = ""

    def __post_init__(self) -> None:
        if self.suite not in EVAL_SUITES:
            raise ConfigError(
                f"eval.suite = {self.suite!r} is unknown; choose one of {sorted(EVAL_SUITES)} (eval=yaw_grid|...)."
            )
        if self.suite != self.kind:
            raise ConfigError(
                f"eval.suite = {self.suite!r} but the eval group holds {self.kind!r}; use eval={self.suite}."
            )
        if not self.duration_s > 0:
            raise ConfigError(f"eval.duration_s = {self.duration_s:g} must be > 0 seconds.")
        if not self.duration_s <= MAX_EVAL_S:
            raise ConfigError(f"eval.duration_s = {self.duration_s:g} must be <= {MAX_EVAL_S:g} s (a day of swimming).")

    def kwargs(self) -> dict:
        """The suite function's keyword arguments."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "suite"}


@dataclass
class YawGridSuite(SuiteConfig):
    """Figs 8-9: from theta = 0 to every target in (-180, 180] deg at `step_deg`, one batch."""

    suite: str = "yaw_grid"
    step_deg: float = 10.0
    threshold_deg: float = 10.0
    hold_window_s: float = 30.0
    """`last_abs_max_deg` is the largest abs(theta_e) in the run's last this many seconds."""
    kind = "yaw_grid"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.step_deg > 0 or not self.threshold_deg >= 0 or not self.hold_window_s > 0:
            raise ConfigError(
                f"eval.step_deg = {self.step_deg} must be > 0, eval.threshold_deg = {self.threshold_deg} >= 0 and "
                f"eval.hold_window_s = {self.hold_window_s} > 0 (a window longer than the run is the whole run)."
            )
        if not self.step_deg >= MIN_GRID_STEP_DEG:
            raise ConfigError(f"eval.step_deg = {self.step_deg:g} must be >= {MIN_GRID_STEP_DEG} deg (3,600 targets).")


@dataclass
class YawManoeuvreSuite(SuiteConfig):
    """Fig 7: from (0, 0, start_deg) to target_deg."""

    suite: str = "yaw_manoeuvre"
    start_deg: float = -178.0
    target_deg: float = 0.0
    threshold_deg: float = 10.0
    kind = "yaw_manoeuvre"


@dataclass
class WaypointsSuite(SuiteConfig):
    """Fig 10A: the yaw policy steering at waypoints."""

    suite: str = "waypoints"
    duration_s: float = 600.0
    task: dict[str, Any] = field(default_factory=dict)
    """Overrides of the waypoints task (task/waypoints.yaml's keys)."""
    kind = "waypoints"

    def __post_init__(self) -> None:
        super().__post_init__()
        from_mapping(WaypointsConfig, self.task, "eval.task")  # unknown keys and bad values, now


@dataclass
class LineSuite(SuiteConfig):
    """Fig 10B: the yaw policy following a line from several initial poses."""

    suite: str = "line"
    duration_s: float = 300.0
    task: dict[str, Any] = field(default_factory=dict)
    """Overrides of the line task (task/line.yaml's keys)."""
    kind = "line"

    def __post_init__(self) -> None:
        super().__post_init__()
        from_mapping(LineConfig, self.task, "eval.task")  # unknown keys and bad values, now


@dataclass
class RobustnessSuite(YawGridSuite):
    """The yaw grid on fish that differ from the fish group's: for each group of parameters and
    each factor, every parameter of the group scaled by the factor (all cases in one batch)."""

    suite: str = "robustness"
    factors: list[float] = field(default_factory=lambda: [0.5, 0.71, 1.0, 1.41, 2.0])
    groups: list[list[str]] = field(default_factory=lambda: [["J_z", "K_M"], ["C_th"], ["K_j1", "K_j2"]])
    """Fish parameters scaled together, one list per group (named "J_z+K_M" in tables); [C_th] is
    the muscle's time constant tau = C_th / lambda. A list: an override replaces it."""
    kind = "robustness"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.factors or not all(_finite(f) and f > 0 for f in self.factors):
            raise ConfigError(f"eval.factors = {list(self.factors)} must be a non-empty list of numbers > 0.")
        if not self.groups:
            raise ConfigError(
                "eval.groups is empty; give lists of fish parameters, e.g. eval.groups=[[J_z,K_M],[C_th]]"
            )
        for i, params in enumerate(self.groups):
            bad = [p for p in params if p not in PARAM_NAMES or p in FIXED_PARAMS]
            if bad or not params:
                allowed = [n for n in PARAM_NAMES if n not in FIXED_PARAMS]
                raise ConfigError(f"eval.groups[{i}] = {list(params)}: {bad or 'empty'}; choose from {allowed}.")


SUITE_SCHEMAS: dict[str, type[SuiteConfig]] = {
    "robustness": RobustnessSuite,
    "yaw_grid": YawGridSuite,
    "yaw_manoeuvre": YawManoeuvreSuite,
    "waypoints": WaypointsSuite,
    "line": LineSuite,
}


@dataclass
class StrokeControllerConfig:
    """The classical baseline's gains (config group `controller`, fishrl/controllers/heading.py)."""

    amplitude: float = 5.0
    """Square-wave amplitude on u2 (V)."""
    kp: float = 8.0
    """V per rad of heading error."""
    kd: float = 40.0
    """V per rad/s of yaw rate."""
    period_steps: int = 4
    """Stroke period in action steps (4 x 0.5 s = 2 s)."""
    v_max: float = 25.0
    theta_error_index: int = 0
    omega_index: int = 3

    def __post_init__(self) -> None:
        for key in ("amplitude", "kp", "kd", "v_max"):
            _require_numbers(f"controller.{key}", getattr(self, key))
        if not self.v_max > 0 or self.period_steps < 1:
            raise ConfigError(f"controller.v_max = {self.v_max} must be > 0 V and controller.period_steps >= 1.")
        for key in ("theta_error_index", "omega_index"):
            if not 0 <= getattr(self, key) < len(VECTOR_FIELDS):
                raise ConfigError(
                    f"controller.{key} = {getattr(self, key)} is not a column of the observation vector "
                    f"{list(VECTOR_FIELDS)}; choose 0..{len(VECTOR_FIELDS) - 1}."
                )


@dataclass
class EvalConfig:
    """`fishrl-eval` (conf/evaluate.yaml)."""

    eval: Any = MISSING
    """One of SUITE_SCHEMAS; conf/eval/<suite>.yaml names its schema."""
    fish: FishParams = field(default_factory=FishParams)
    sim: SimConfig = field(default_factory=SimConfig)
    controller: StrokeControllerConfig = field(default_factory=StrokeControllerConfig)
    policy: str = "baseline"
    """'baseline' or a policy.pt / training run directory."""
    label: str | None = None
    obs_mode: str | None = None
    """pixels | state (| pixels+temperatures | state+temperatures) for the baseline (default: state);
    a checkpoint brings its own."""
    torch_threads: int = 1
    skip_completed: bool = True
    render: bool = False
    """Also write <suite>.gif and <suite>.mp4: world views of the suite's first four cases."""

    def __post_init__(self) -> None:
        if not isinstance(self.eval, SuiteConfig):
            raise ConfigError(f"eval = {self.eval!r} must be a suite; choose eval={'|'.join(EVAL_SUITES)}.")
        if self.obs_mode is not None:
            obs_of(self.obs_mode)  # refuses an unknown key
        if not 1 <= self.torch_threads <= MAX_TORCH_THREADS:
            raise ConfigError(f"torch_threads = {self.torch_threads!r} must be an integer in [1, {MAX_TORCH_THREADS}].")


# ============================================================================ simulation CLI
@dataclass
class SimulateConfig:
    """`fishrl-simulate` (conf/simulate.yaml)."""

    fish: FishParams = field(default_factory=FishParams)
    sim: SimConfig = field(default_factory=SimConfig)
    input: Any = None
    """An open-loop signal with its `_target_` (conf/input/: step | square | sine | file)."""
    duration: float = 20.0
    precision: str = "float32"
    pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Initial x (cm), y (cm), theta (rad); the fish starts at rest."""
    out: str | None = None
    """CSV path; its PNG is written beside it (default: <run folder>/trajectory.csv)."""
    plot: bool = True
    render: bool = False
    torch_threads: int = 1

    def __post_init__(self) -> None:
        if len(self.pose) != 3:
            raise ConfigError(f"pose = {list(self.pose)} must be [x (cm), y (cm), theta (rad)].")
        _require_numbers("pose", self.pose, length=3)
        signal = self.input if isinstance(self.input, Mapping) else {}
        if str(signal.get("_target_", "")).endswith("FileInput"):  # read at instantiation: look now
            path = str(signal.get("path", ""))
            if path not in ("", "???") and not Path(path).is_file():
                raise ConfigError(
                    f"input.path = {path!r} is not a file; give a CSV with columns t,u1,u2, e.g. input.path=U.csv."
                )
        if self.out is not None and str(self.out).lower().endswith(".png"):  # the plot goes to <out>.png
            raise ConfigError(
                f"out = {self.out!r} is the CSV's path (its plot is written beside it as .png); "
                "give a .csv name, e.g. out=T.csv."
            )
        if not (_finite(self.duration) and self.duration > 0):
            raise ConfigError(f"duration = {self.duration!r} must be a positive number of seconds.")
        if self.precision not in PRECISIONS:
            raise ConfigError(f"precision = {self.precision!r} is unknown; choose one of {PRECISIONS}.")


# ============================================================================ conversion
_TYPE_WORDS = {"Float": "a number", "Integer": "an integer", "String": "a string"}


def _fields(cls: type) -> set[str]:
    return {f.name for f in dataclasses.fields(cls)}


def check_keys(node: Any, path: str, app: str) -> None:
    """Refuse keys that a node's schema does not have (`+key=value` adds them past Hydra's check)."""
    if isinstance(node, DictConfig):
        cls = OmegaConf.get_type(node)
        known = _fields(cls) if dataclasses.is_dataclass(cls) else None
        for key in node.keys():
            if key == "hydra" and not path:
                continue
            if known is not None and key not in known:
                raise ConfigError(unknown_key_message(path or app, str(key), known))
            if known is not None:  # untyped mappings (eval.task) are checked where they are built
                check_keys(node._get_node(key), f"{path}.{key}" if path else str(key), app)


def typed(cfg: DictConfig, app: str, prefix: str = "") -> Any:
    """The composed config as typed objects, every check run; ConfigError if not."""
    check_keys(cfg, prefix, app)
    plain = cfg.copy()
    with_flag = OmegaConf.is_struct(plain)
    OmegaConf.set_struct(plain, False)
    plain.pop("hydra", None)
    OmegaConf.set_struct(plain, with_flag)
    try:
        return OmegaConf.to_object(plain)
    except ConfigError:
        raise
    except Exception as err:  # noqa: BLE001 - OmegaConf's errors, said in our words
        raise explain(err, app, prefix) from err


def explain(err: BaseException, app: str, prefix: str = "") -> ConfigError:
    """Hydra's and OmegaConf's config errors as one message that names the key and the fix
    (`prefix`: the group a node was built for, when its keys are relative to it)."""
    cause = err.__cause__ or err
    text = str(cause)

    def _full_key(text: str) -> str:
        m = re.search(r"full_key: (\S+)", text)
        key = m.group(1) if m else "?"
        return f"{prefix}.{key}" if prefix else key

    m = re.search(r"Key '([^']+)' not in '(\w+)'", text)
    if m:
        key, owner = m.groups()
        parent = _full_key(text).rpartition(".")[0]
        schemas = {c.__name__: c for c in _all_schemas()}
        valid = _fields(schemas[owner]) if owner in schemas else set()
        return ConfigError(unknown_key_message(parent or app, key, valid))
    m = re.search(r"Value '(.*)' of type '(\w+)' could not be converted to (\w+)", text)
    if m:
        value, vtype, want = m.groups()
        return ConfigError(f"{_full_key(text)} = {value!r} ({vtype}) must be {_TYPE_WORDS.get(want, want)}.")
    m = re.search(r"Value '(.*)' is not a valid bool", text)
    if m:
        return ConfigError(f"{_full_key(text)} = {m.group(1)!r} must be true or false.")
    m = re.search(r"Could not find '([^']+)'", text)
    if m:
        group, _, option = m.group(1).rpartition("/")
        options = re.findall(r"^\t(\S+)$", text, re.M)
        hint = f"; choose one of {', '.join(options)}" if options else ""
        return ConfigError(f"{group}={option}: there is no conf/{group}/{option}.yaml{hint}.")
    if "Missing mandatory value" in text:
        return ConfigError(f"{_full_key(text)} must be given (it has no default), e.g. {_full_key(text)}=<value>.")
    first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
    if type(err).__name__ == "OverrideParseException":
        return ConfigError(
            f"{app}: cannot parse the command line ({first}). A value with '=', ',', spaces or brackets must "
            "be quoted for Hydra, e.g. 'policy=\"outputs/train/a=b/checkpoints/policy.pt\"'."
        )
    return ConfigError(f"{app}: {first}")


def from_mapping(cls: type, data: Any, group: str) -> Any:
    """A typed `cls` from a plain mapping (or a DictConfig), checked as a composed config is."""
    node = OmegaConf.structured(cls)
    try:
        node = OmegaConf.merge(node, data or {})
    except Exception as err:  # noqa: BLE001 - OmegaConf's errors, said in our words
        raise explain(err, group, prefix=group) from err
    return typed(node, group, prefix=group)


def _all_schemas() -> list[type]:
    return [c for c in globals().values() if isinstance(c, type) and dataclasses.is_dataclass(c)]


# ============================================================================ registration
def register_configs() -> None:
    """Put the schemas in Hydra's ConfigStore: the CLIs' top-level configs name `<cli>_schema`
    first in their defaults list, each task and eval file names `/schema/<group>/<name>`."""
    from hydra.core.config_store import ConfigStore

    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=TrainConfig)
    cs.store(name="evaluate_schema", node=EvalConfig)
    cs.store(name="simulate_schema", node=SimulateConfig)
    for name, node in TASK_SCHEMAS.items():
        cs.store(group="schema/task", name=name, node=node)
    for name, node in SUITE_SCHEMAS.items():
        cs.store(group="schema/eval", name=name, node=node)


register_configs()
