"""`fishrl-design`'s schemas: what a builder of the fish chooses (`design`), the fixed gaits each
design is measured under (`gait`), and the top-level config."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from fishrl.config.checks import _finite
from fishrl.config.physics import FishParams, SimConfig
from fishrl.errors import ConfigError

BODY_CM = 15.0  # Table 1's l1 + l2 + l3, which every design keeps
LINK_CM = (3.0, 7.0)  # each link's length between these
SCALE = (0.5, 2.0)  # the SCP stiffness, damping and thermal constant as factors of Table 1's
SUPPLY_V = (10.0, 25.0)  # the supply voltage; Table 1's V_max is the top


@dataclass
class DesignConfig:
    """One design of the fish (config group `design`). Defaults are Table 1's fish."""

    head_share: float = 0.5
    """Where l1 lies in its range [3, 7] cm (0: 3 cm, 1: 7 cm)."""
    body_share: float = 0.5
    """Where l2 lies in the range the 15 cm body and l1 leave it (each link 3-7 cm); l3 is the rest."""
    k_m_scale: float = 1.0
    """The SCP muscles' stiffness k_m as a factor of Table 1's (0.5-2)."""
    b_m_scale: float = 1.0
    """The SCP muscles' damping b_m as a factor of Table 1's (0.5-2)."""
    c_m_scale: float = 1.0
    """The SCP muscles' thermal constant c_m (force per degC) as a factor of Table 1's (0.5-2)."""
    supply_v: float = 25.0
    """The supply voltage (V, 10-25): the gaits' amplitude and the clip of every input (V_max)."""

    def __post_init__(self) -> None:
        ranges = {"head_share": (0.0, 1.0), "body_share": (0.0, 1.0), "supply_v": SUPPLY_V}
        ranges.update(dict.fromkeys(("k_m_scale", "b_m_scale", "c_m_scale"), SCALE))
        for name, (lo, hi) in ranges.items():
            value = getattr(self, name)
            if not _finite(value) or not lo <= value <= hi:
                raise ConfigError(f"design.{name} = {value!r} must be a number in [{lo}, {hi}].")

    def links_cm(self) -> tuple[float, float, float]:
        """(l1, l2, l3): l1 from `head_share`, l2 from `body_share` within what keeps l3 in range."""
        lo, hi = LINK_CM
        l1 = lo + self.head_share * (hi - lo)
        l2_lo, l2_hi = max(lo, BODY_CM - l1 - hi), min(hi, BODY_CM - l1 - lo)
        l2 = l2_lo + self.body_share * (l2_hi - l2_lo)
        return l1, l2, BODY_CM - l1 - l2

    def fish(self, base: FishParams) -> FishParams:
        """`base` (Table 1's) built to this design."""
        l1, l2, l3 = self.links_cm()
        return base.replace(
            l1=l1,
            l2=l2,
            l3=l3,
            k_m=base.k_m * self.k_m_scale,
            b_m=base.b_m * self.b_m_scale,
            c_m=base.c_m * self.c_m_scale,
            V_max=self.supply_v,
        )


@dataclass
class GaitConfig:
    """The fixed open-loop gaits every design swims (config group `gait`): a tail beat for speed and
    one-sided tail strokes for turning, each a square wave on u2 at the design's supply voltage."""

    period_s: float = 2.0
    """The square wave's period (s), a whole number of action steps (t_a = 0.5 s)."""
    duration_s: float = 60.0
    """Seconds each gait swims."""
    settle_s: float = 20.0
    """Seconds of start-up left out of the measurement (the muscles heat up to their cycle)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not _finite(value) or value <= 0:
                raise ConfigError(f"gait.{f.name} = {value!r} must be a number > 0.")
        if self.settle_s >= self.duration_s:
            raise ConfigError(
                f"gait.settle_s = {self.settle_s} must be below gait.duration_s = {self.duration_s}: "
                "something must be left to measure."
            )


@dataclass
class DesignStudyConfig:
    """`fishrl-design` (conf/design.yaml): one design measured under the gaits; a sweep over
    `design.*` (`-m +tune=design`) is the study."""

    fish: FishParams = field(default_factory=FishParams)
    sim: SimConfig = field(default_factory=SimConfig)
    design: DesignConfig = field(default_factory=DesignConfig)
    gait: GaitConfig = field(default_factory=GaitConfig)
