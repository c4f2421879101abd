"""`fishrl-simulate`'s top-level schema."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fishrl.config.checks import _finite, _require_numbers
from fishrl.config.physics import PRECISIONS, FishParams, SimConfig
from fishrl.errors import ConfigError


@dataclass
class SimulateConfig:
    """`fishrl-simulate` (conf/simulate.yaml)."""

    fish: FishParams = field(default_factory=FishParams)
    sim: SimConfig = field(default_factory=SimConfig)
    input: Any = None
    """An open-loop signal with its `_target_` (conf/input/: step | square | sine | file)."""
    duration: float = 20.0
    """Seconds to simulate (a whole number of physics steps of sim.t_s)."""
    precision: str = "float32"
    """The state's storage: 'float32' or 'float64'."""
    pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Initial x (cm), y (cm), theta (rad); the fish starts at rest."""
    out: str | None = None
    """CSV path; its PNG is written beside it (default: <run folder>/trajectory.csv)."""
    plot: bool = True
    """Also draw the trajectory's PNG beside the CSV."""
    render: bool = False
    """Also write a world-view video of the run."""
    torch_threads: int = 1
    """Threads torch may use."""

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
