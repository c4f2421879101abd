"""Reward, observation and env schemas (config groups `reward`, `obs`, `env`), and the observation layout."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from fishrl.config.checks import _finite
from fishrl.config.physics import FIXED_PARAMS, PARAM_NAMES
from fishrl.errors import ConfigError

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
    """What the effort term R penalises: 'voltages' (V1..V4, squared; the paper's reading) or 'inputs' (u1, u2)."""
    heading_abs: float = 0.0
    """Weight of an added -eta * heading_abs * abs(theta_e) (rad) in the heading term; 0: Eq 22 as
    printed. Beyond the paper: near the target theta_e^2 vanishes (3 deg: 0.003 rad^2), so the
    quadratic term barely pays for the last degrees; abs(theta_e) pays for them at a constant rate."""
    hold_bonus: float = 0.0
    """Weight of an added +eta * hold_bonus while abs(theta_e) < hold_deg, in the heading term; 0:
    Eq 22 as printed. Beyond the paper: pays for being within the hold target's band itself."""
    hold_deg: float = 5.0
    """The band of `hold_bonus` (deg): the hold target's 5 deg."""
    hold_bonus_max_speed: float = float("inf")
    """`hold_bonus` pays only while the commanded speed v* is at most this (cm/s); inf: at every v*.
    0 with a speed command pays it in hold episodes only, so that in a go episode holding the
    heading does not pay as much as swimming (`experiment=ablations/agent_rl_bonus_in_hold`)."""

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
        if not (_finite(self.hold_bonus) and self.hold_bonus >= 0 and _finite(self.hold_deg) and self.hold_deg > 0):
            raise ConfigError(
                f"reward.hold_bonus = {self.hold_bonus!r} must be >= 0 (0: Eq 22) and reward.hold_deg = "
                f"{self.hold_deg!r} > 0, both finite."
            )
        if not self.hold_bonus_max_speed >= 0:  # inf allowed, NaN and negatives not
            raise ConfigError(
                f"reward.hold_bonus_max_speed = {self.hold_bonus_max_speed!r} must be a speed >= 0 cm/s "
                "(inf: the bonus pays at every commanded speed)."
            )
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
    """Half-width at the tail tip (cm)."""
    tail_mid: float = 0.45
    """Half-width halfway along the tail link (cm)."""
    tail_joint: float = 1.2
    """Half-width at the tail joint (cm)."""
    body_mid: float = 1.9
    """Half-width halfway along the body link (cm)."""
    head_joint: float = 2.1
    """Half-width at the head joint (cm)."""
    head_mid: float = 1.8
    """Half-width halfway along the head link (cm)."""
    head_tip: float = 1.1
    """Half-width at the head tip (cm)."""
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
        if not (_finite(self.rho) and MIN_RHO <= self.rho <= self.size):  # beyond: no fish, or an overflow
            raise ConfigError(
                f"obs.rho = {self.rho!r} must be a number of pixels per cm in [{MIN_RHO}, obs.size = {self.size}] "
                "(Table 1: 5); the whole fish must be drawn in the image (check_fish_drawn)."
            )
        for f in fields(self.shape):
            value = getattr(self.shape, f.name)
            if f.name == "points":
                if not isinstance(value, int) or value < 8:
                    raise ConfigError(f"obs.shape.points = {value!r} must be an integer >= 8 outline points.")
            elif not (_finite(value) and value >= 0):
                raise ConfigError(f"obs.shape.{f.name} = {value!r} must be a finite number >= 0 cm.")
        if self.filler not in FILLERS:
            raise ConfigError(f"render.filler = {self.filler!r} is unknown; choose one of {FILLERS}.")


MIN_RHO = 0.01  # pixels per cm: a 15 cm fish is then a fraction of a pixel
MIN_FISH_PX = 8  # the fewest pixels a straight fish may span in its image


def check_fish_drawn(render: RenderConfig, l1: float, l2: float, l3: float) -> None:
    """Refuse images that cannot show the fish: link 2 is centred in the image, so a straight fish
    reaches `l2 / 2 + max(l1 + nose, l3 + tail_fin)` cm from the centre, which must fit in half the
    image, and the fish must span at least MIN_FISH_PX pixels (obs.rho = 1e-30 trained on empty
    images, 1e20 on images all fish)."""
    shape = render.shape
    reach_cm = l2 / 2 + max(l1 + shape.nose, l3 + shape.tail_fin)
    length_cm = l1 + l2 + l3 + shape.nose + shape.tail_fin
    reach_px, length_px = render.rho * reach_cm, render.rho * length_cm
    if reach_px > render.size / 2 or length_px < MIN_FISH_PX:
        largest = render.size / 2 / reach_cm
        raise ConfigError(
            f"obs.rho = {render.rho:g} px/cm with obs.size = {render.size} does not draw the fish "
            f"(l1, l2, l3 = {l1:g}, {l2:g}, {l3:g} cm): it would span {length_px:.3g} px and reach {reach_px:.3g} px "
            f"from the centre of a {render.size}-px image. Choose obs.rho in [{MIN_FISH_PX / length_cm:.3g}, "
            f"{largest:.3g}] (Table 1: 5), or a larger obs.size."
        )


CAMERA_FRAMES = ("ego", "world")


@dataclass
class CameraConfig:
    """The overhead camera frame of obs=camera (fishrl/render/camera.py; config group `obs`, key `camera`)."""

    frame: str = "ego"
    """'ego' (the frame turns with the fish: its head points right) or 'world' (north up)."""
    rho: float = 4.0
    """Pixels per cm of the camera frame (obs.size pixels wide: 128 px at 4 px/cm is 32 cm of tank)."""
    trail_steps: int = 10
    """Past positions drawn as the recent path, one per action step (10 x t_a = 5 s)."""
    ray_cm: float = 15.0
    """Length of the ray drawn along the heading to hold (cm; the nose is ~8.4 cm ahead of the centre)."""
    lag_steps: int = 1
    """The frame overlaid at level 128 is the one this many action steps before (1: Eq 21's t_o =
    t_a, as the body image; more shows a slow turn as a wider step of the ray)."""

    def __post_init__(self) -> None:
        if self.frame not in CAMERA_FRAMES:
            raise ConfigError(f"obs.camera.frame = {self.frame!r} is unknown; choose one of {CAMERA_FRAMES}.")
        if not (_finite(self.rho) and self.rho > 0):
            raise ConfigError(f"obs.camera.rho = {self.rho!r} must be a number of pixels per cm > 0 (e.g. 4).")
        if not isinstance(self.trail_steps, int) or not 0 <= self.trail_steps <= 1000:
            raise ConfigError(f"obs.camera.trail_steps = {self.trail_steps!r} must be an integer in [0, 1000].")
        if not isinstance(self.lag_steps, int) or not 1 <= self.lag_steps <= 100:
            raise ConfigError(f"obs.camera.lag_steps = {self.lag_steps!r} must be an integer in [1, 100].")
        if not (_finite(self.ray_cm) and self.ray_cm > 0):
            raise ConfigError(f"obs.camera.ray_cm = {self.ray_cm!r} must be a length in cm > 0 (e.g. 15).")


OBS_MODES = ("pixels", "state", "camera")


def image_channels(mode: str) -> int:
    """The images' channels of an obs mode: the body image, and for obs=camera its camera frame."""
    return 2 if mode == "camera" else 1


OBS_KEYS = OBS_MODES + tuple(f"{m}+temperatures" for m in OBS_MODES)
"""What a checkpoint records of its observation: the mode, and whether the temperatures were in it."""
OBS_KEYS_HINT = "choose pixels, state or camera (or pixels+temperatures, state+temperatures, camera+temperatures)"


def obs_of(key: str, name: str = "obs_mode") -> dict:
    """The `obs` group that gives the observation `key` names ('state', 'pixels+temperatures', ...);
    an unknown key is refused under the `name` the user gave it."""
    if key not in OBS_KEYS:
        raise ConfigError(f"{name} = {key!r} is unknown; {OBS_KEYS_HINT}.")
    mode, _, extra = key.partition("+")
    return {"mode": mode, "temperatures": extra == "temperatures"}


VECTOR_FIELDS = ("theta_error", "vx", "vy", "omega", "omega_target", "speed_target", "alpha_target")
COMMAND_FIELDS = ("omega_target", "speed_target", "alpha_target")
"""obs=camera's whole vector: the command, no sensor."""
STATE_EXTRA_FIELDS = ("psi1", "psi1_dot", "psi2", "psi2_dot")
TEMPERATURE_FIELDS = ("dT1", "dT2", "dT3", "dT4")
TEMPERATURE_SCALE = 50.0
"""degC per observed unit: the muscles run 0-80 degC above ambient, the other inputs are O(1)."""


@dataclass
class ObsConfig:
    """What the agent sees (config group `obs`)."""

    mode: str = "pixels"
    """'pixels' (image + vector, the paper), 'state' (the image replaced by psi1, psi1_dot,
    psi2, psi2_dot: ablations and fast training) or 'camera' (the image and an overhead camera
    frame as two channels, the vector only the command: no sensor; beyond the paper)."""
    size: int = 128
    """Image side p = q (pixels; Table 1: 128)."""
    rho: float = 5.0
    """Pixels per cm of the body image (Eq 19's scale)."""
    filler: str = "numba"
    """Polygon filler: 'numba' (scanline, exact mirror symmetry) or 'opencv' (cv2.fillPoly)."""
    shape: BodyShape = field(default_factory=BodyShape)
    camera: CameraConfig = field(default_factory=CameraConfig)
    """The camera frame's settings (read by obs=camera only)."""
    temperatures: bool = False
    """Append the four muscles' temperatures above ambient (dT1..dT4, in units of 50 degC) to the
    vector: the hidden state that decides what the next voltage does (beyond the paper, which
    observes only the image and the task vector)."""

    def __post_init__(self) -> None:
        if self.mode not in OBS_MODES:
            raise ConfigError(
                f"obs.mode = {self.mode!r} is unknown; choose one of {OBS_MODES} (obs=pixels|state|camera)."
            )
        self.render  # noqa: B018 - validates size, rho and filler now, not when the renderer is built

    @property
    def key(self) -> str:
        """The observation's name in a checkpoint and in evaluation (`OBS_KEYS`)."""
        return self.mode + ("+temperatures" if self.temperatures else "")

    @property
    def images(self) -> bool:
        """Whether the env draws images (obs=pixels and obs=camera)."""
        return self.mode != "state"

    @property
    def channels(self) -> int:
        """Image channels (`image_channels`)."""
        return image_channels(self.mode)

    @property
    def render(self) -> RenderConfig:
        return RenderConfig(size=self.size, rho=self.rho, filler=self.filler, shape=self.shape)

    @property
    def vector_fields(self) -> tuple[str, ...]:
        extra = (STATE_EXTRA_FIELDS if self.mode == "state" else ()) + (TEMPERATURE_FIELDS if self.temperatures else ())
        return (COMMAND_FIELDS if self.mode == "camera" else VECTOR_FIELDS) + extra


@dataclass
class EnvConfig:
    """Batching and episode length (config group `env`)."""

    num_envs: int = 1
    """Fish simulated side by side in one batched env (one physics kernel call for all)."""
    t_total: float = 300.0
    """Episode length (s); truncation after t_total / t_a action steps."""
    seed: int = 0
    """Seed of the env's own generator (start headings, targets, randomization); training seeds it from `seed`."""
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
