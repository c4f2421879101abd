"""`fishrl-eval`'s schemas: the suites (config group `eval`), the classical controller, the top-level config."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

from omegaconf import MISSING

from fishrl.config.checks import MAX_TORCH_THREADS, _finite, _require_numbers
from fishrl.config.convert import from_mapping
from fishrl.config.observation import VECTOR_FIELDS, obs_of
from fishrl.config.physics import FIXED_PARAMS, PARAM_NAMES, FishParams, SimConfig
from fishrl.config.task import LineConfig, WaypointsConfig
from fishrl.config.train import MAX_EVAL_S, MIN_GRID_STEP_DEG
from fishrl.errors import ConfigError
from fishrl.registry import Registry

SUITE_SCHEMAS: Registry[type[SuiteConfig]] = Registry("eval.suite", "eval=yaw_grid|...", stamp="kind")


@dataclass
class SuiteConfig:
    """What every evaluation suite shares."""

    suite: str = MISSING
    """Which suite: yaw_grid, yaw_manoeuvre, waypoints, line or robustness (set by the eval group)."""
    duration_s: float = 60.0
    """Seconds each case swims."""

    kind = ""  # the suite this schema serves, set by @SUITE_SCHEMAS.add

    def __post_init__(self) -> None:
        SUITE_SCHEMAS.lookup(self.suite)  # an unknown suite is refused with the choices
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

    def cases(self) -> int:
        """How many fish the suite swims at once, one per case (its rollout records each at every step)."""
        return 1


@SUITE_SCHEMAS.add("yaw_grid")
@dataclass
class YawGridSuite(SuiteConfig):
    """Figs 8-9: from theta = 0 to every target in (-180, 180] deg at `step_deg`, one batch."""

    suite: str = "yaw_grid"
    step_deg: float = 10.0
    """Spacing of the grid's targets (deg): 10 gives 36, one fish each."""
    threshold_deg: float = 10.0
    """A target counts as settled once abs(theta_e) <= this (deg)."""
    hold_window_s: float = 30.0
    """`last_abs_max_deg` is the largest abs(theta_e) in the run's last this many seconds."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.step_deg > 0 or not self.threshold_deg >= 0 or not self.hold_window_s > 0:
            raise ConfigError(
                f"eval.step_deg = {self.step_deg} must be > 0, eval.threshold_deg = {self.threshold_deg} >= 0 and "
                f"eval.hold_window_s = {self.hold_window_s} > 0 (a window longer than the run is the whole run)."
            )
        if not self.step_deg >= MIN_GRID_STEP_DEG:
            raise ConfigError(f"eval.step_deg = {self.step_deg:g} must be >= {MIN_GRID_STEP_DEG} deg (3,600 targets).")

    def cases(self) -> int:
        return int(360.0 / self.step_deg + 1e-9)  # grid_targets_deg's count, without importing the suites


@SUITE_SCHEMAS.add("yaw_manoeuvre")
@dataclass
class YawManoeuvreSuite(SuiteConfig):
    """Fig 7: from (0, 0, start_deg) to target_deg."""

    suite: str = "yaw_manoeuvre"
    start_deg: float = -178.0
    """The fish's start heading (deg)."""
    target_deg: float = 0.0
    """theta* (deg)."""
    threshold_deg: float = 10.0
    """Settled once abs(theta_e) <= this (deg)."""


@SUITE_SCHEMAS.add("waypoints")
@dataclass
class WaypointsSuite(SuiteConfig):
    """Fig 10A: the yaw policy steering at waypoints."""

    suite: str = "waypoints"
    duration_s: float = 600.0
    task: dict[str, Any] = field(default_factory=dict)
    """Overrides of the waypoints task (task/waypoints.yaml's keys)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        from_mapping(WaypointsConfig, self.task, "eval.task")  # unknown keys and bad values, now


@SUITE_SCHEMAS.add("line")
@dataclass
class LineSuite(SuiteConfig):
    """Fig 10B: the yaw policy following a line from several initial poses."""

    suite: str = "line"
    duration_s: float = 300.0
    task: dict[str, Any] = field(default_factory=dict)
    """Overrides of the line task (task/line.yaml's keys)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        from_mapping(LineConfig, self.task, "eval.task")  # unknown keys and bad values, now

    def cases(self) -> int:
        return len(from_mapping(LineConfig, self.task, "eval.task").init_poses)


@SUITE_SCHEMAS.add("robustness")
@dataclass
class RobustnessSuite(YawGridSuite):
    """The yaw grid on fish that differ from the fish group's: for each group of parameters and
    each factor, every parameter of the group scaled by the factor (all cases in one batch)."""

    suite: str = "robustness"
    factors: list[float] = field(default_factory=lambda: [0.5, 0.71, 1.0, 1.41, 2.0])
    """Factors each group's parameters are scaled by, one batch of the grid per factor."""
    groups: list[list[str]] = field(default_factory=lambda: [["J_z", "K_M"], ["C_th"], ["K_j1", "K_j2"]])
    """Fish parameters scaled together, one list per group (named "J_z+K_M" in tables); [C_th] is
    the muscle's time constant tau = C_th / lambda. A list: an override replaces it."""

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

    def cases(self) -> int:
        return super().cases() * len(self.factors) * len(self.groups)


EVAL_SUITES = tuple(SUITE_SCHEMAS)  # in the order they are defined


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
    """The voltage limit (V)."""
    theta_error_index: int = 0
    """Column of theta_e in the observation vector."""
    omega_index: int = 3
    """Column of the yaw rate in the observation vector."""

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
    """'baseline', a policy checkpoint, or a training run directory (its kept `policy_best.pt`, else `policy.pt`)."""
    label: str | None = None
    """The name in tables and figures. None: 'baseline' or the run's folder name; 'card': from the
    run's card.json (`fishrl.run.card.card_label`), so that a multirun over policies labels each one."""
    obs_mode: str | None = None
    """pixels | state (| pixels+temperatures | state+temperatures) for the baseline (default: state);
    a checkpoint brings its own."""
    torch_threads: int = 1
    """Threads torch may use."""
    skip_completed: bool = True
    """A multirun job whose status.json says complete is not run again."""
    render: bool = False
    """Also write <suite>.gif and <suite>.mp4: world views of four of the suite's cases, spread over it."""
    other_fish: bool = False
    """Evaluate on the `fish` given even where the policy's checkpoint records another fish that it
    was trained on (false: such a mismatch is refused, naming the parameters)."""

    def __post_init__(self) -> None:
        if not isinstance(self.eval, SuiteConfig):
            raise ConfigError(f"eval = {self.eval!r} must be a suite; choose eval={'|'.join(EVAL_SUITES)}.")
        if self.obs_mode is not None:
            obs_of(self.obs_mode)  # refuses an unknown key
        if not 1 <= self.torch_threads <= MAX_TORCH_THREADS:
            raise ConfigError(f"torch_threads = {self.torch_threads!r} must be an integer in [1, {MAX_TORCH_THREADS}].")
