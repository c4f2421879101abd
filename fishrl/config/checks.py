"""Shared checks of the config schemas: number and pose validation, limits that catch typos."""

from __future__ import annotations

import math
from typing import Any

from fishrl.errors import ConfigError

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
