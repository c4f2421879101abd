"""Open-loop input signals for `fishrl-simulate` (config group `input`).

Each signal gives the action [u1, u2] (V) held over each action step t_a (zero-order hold), as an
`(n_actions, 2)` float64 tensor: action k acts on [k t_a, (k + 1) t_a).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from fishrl.errors import ConfigError

CHANNELS = ("u1", "u2", "both")


def _channels(channel: str, values: np.ndarray) -> torch.Tensor:
    if channel not in CHANNELS:
        raise ConfigError(f"input.channel = {channel!r} is unknown; choose one of {CHANNELS}.")
    u = np.zeros((len(values), 2))
    if channel in ("u1", "both"):
        u[:, 0] = values
    if channel in ("u2", "both"):
        u[:, 1] = values
    return torch.from_numpy(u)


def _action_times(n_actions: int, t_a: float) -> np.ndarray:
    return np.arange(n_actions) * t_a


@dataclass
class StepInput:
    """u = (u1, u2) from t_start on, zero before."""

    u1: float = 0.0
    u2: float = 25.0
    t_start: float = 0.0

    def actions(self, n_actions: int, t_a: float) -> torch.Tensor:
        on = (_action_times(n_actions, t_a) >= self.t_start - 1e-9).astype(float)
        return torch.from_numpy(np.stack([on * self.u1, on * self.u2], axis=1))


@dataclass
class SquareInput:
    """A square wave: bias + amplitude for the first `duty` of each period, bias - amplitude after.

    `one_sided: true` drops the negative half (a stroke, then rest), which turns the fish.
    """

    amplitude: float = 25.0
    period: float = 2.0
    duty: float = 0.5
    bias: float = 0.0
    one_sided: bool = False
    channel: str = "u2"

    def actions(self, n_actions: int, t_a: float) -> torch.Tensor:
        if self.period <= 0 or not 0 < self.duty < 1:
            raise ConfigError(f"input.period = {self.period} must be > 0 and input.duty = {self.duty} in (0, 1).")
        phase = np.mod(_action_times(n_actions, t_a) + 1e-9, self.period) / self.period
        high = phase < self.duty
        low = 0.0 if self.one_sided else -self.amplitude
        return _channels(self.channel, self.bias + np.where(high, self.amplitude, low))


@dataclass
class SineInput:
    """bias + amplitude sin(2 pi f t + phase), sampled at the start of each action step."""

    amplitude: float = 25.0
    frequency: float = 0.5
    phase: float = 0.0
    bias: float = 0.0
    channel: str = "u2"

    def actions(self, n_actions: int, t_a: float) -> torch.Tensor:
        t = _action_times(n_actions, t_a)
        return _channels(
            self.channel, self.bias + self.amplitude * np.sin(2 * math.pi * self.frequency * t + self.phase)
        )


@dataclass
class FileInput:
    """A CSV with columns t,u1,u2; each row's action holds from its t until the next row's.

    Times must be increasing multiples of t_a. Before the first row the input is zero; after the
    last row its action holds.
    """

    path: str = "???"

    def load(self) -> pd.DataFrame:
        """The table as floats, refusing (with the file, row and column) whatever is not one."""
        path = Path(self.path)
        if self.path in ("???", "") or not path.is_file():
            raise ConfigError(
                f"input.path = {self.path!r} is not a file; give a CSV with columns t,u1,u2, "
                "e.g. input=file input.path=U.csv."
            )
        with path.open("rb") as f:
            head = f.read(8192)
        if b"\0" in head:
            raise ConfigError(f"{path} is a binary file, not a CSV; give a text file with the header t,u1,u2.")
        try:
            raw = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
        except pd.errors.EmptyDataError:
            raise ConfigError(f"{path} is empty; it needs the header t,u1,u2 and one row per input change.") from None
        except pd.errors.ParserError as err:
            raise ConfigError(
                f"{path} is not a well-formed CSV ({err}); every row needs the header's fields t,u1,u2."
            ) from None
        except UnicodeDecodeError:
            raise ConfigError(f"{path} is not UTF-8 text; give a CSV with the header t,u1,u2.") from None
        missing = {"t", "u1", "u2"} - set(raw.columns)
        if missing:
            raise ConfigError(
                f"{path} lacks column(s) {sorted(missing)}; it has {list(raw.columns)}. The header must be t,u1,u2."
            )
        if raw.empty:
            raise ConfigError(f"{path} has a header but no rows; add one row t,u1,u2 per input change.")
        table = pd.DataFrame(index=raw.index)
        for column in ("t", "u1", "u2"):
            values = pd.to_numeric(raw[column].str.strip(), errors="coerce")
            bad = ~np.isfinite(values.to_numpy(float))
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                cell = raw[column].iloc[i]
                what = "is empty" if cell.strip() == "" else f"= {cell!r} is not a finite number"
                raise ConfigError(
                    f"{path}, data row {i + 1}, column {column} {what}; every t, u1, u2 must be a "
                    "finite number (t in s, u in V)."
                )
            table[column] = values.astype(float)
        if not table["t"].is_monotonic_increasing or table["t"].duplicated().any():
            raise ConfigError(f"{path}: column t must be strictly increasing.")
        return table

    def actions(self, n_actions: int, t_a: float) -> torch.Tensor:
        table = self.load()
        t = table["t"].to_numpy(float)
        k = t / t_a
        off = np.abs(k - np.round(k)) > 1e-6
        if off.any():
            raise ConfigError(
                f"{self.path}: t = {t[off][0]} is not a multiple of t_a = {t_a} s; "
                "inputs change only at action steps (zero-order hold)."
            )
        rows = np.searchsorted(np.round(k).astype(np.int64), np.arange(n_actions), side="right") - 1
        u = np.zeros((n_actions, 2))
        valid = rows >= 0
        u[valid] = table[["u1", "u2"]].to_numpy(float)[rows[valid]]
        return torch.from_numpy(u)
