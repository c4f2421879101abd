"""Parameter tables of the fish for the simulator (the dataclasses live in `fishrl.config.physics`).

All mechanical numbers are used in one g-cm-s system exactly as Table 1 prints them, and the
electro-thermal ones in V, ohm, W*s/degC, W/degC and degC (SPEC "Units"): no conversion anywhere.

`FishParams` holds one fish. A batch of fish is a `(B, P)` tensor (`ParamTable`) whose columns are
the fields of `FishParams` in order, so fish in one batch may differ (domain randomization,
parameter sweeps in one batch).
"""

from __future__ import annotations

from collections.abc import Sequence

import torch

from fishrl.config import PARAM_NAMES, FishParams, SimConfig
from fishrl.errors import ConfigError

PARAM_INDEX: dict[str, int] = {n: i for i, n in enumerate(PARAM_NAMES)}


def fish_table(fish: FishParams, batch_size: int = 1, dtype: torch.dtype | None = None) -> torch.Tensor:
    """A `(batch_size, P)` parameter table with `fish` in every row."""
    row = torch.tensor([getattr(fish, n) for n in PARAM_NAMES], dtype=dtype or torch.float32)
    return row.expand(batch_size, -1).contiguous()


def stack_params(fish: Sequence[FishParams], dtype: torch.dtype = torch.float32) -> torch.Tensor:
    """A `(len(fish), P)` table: one row per fish, so each fish of a batch has its own model."""
    if not fish:
        raise ConfigError("stack_params needs at least one FishParams.")
    return torch.cat([fish_table(f, 1, dtype) for f in fish], dim=0)


def param_table(
    params: FishParams | Sequence[FishParams] | torch.Tensor,
    batch_size: int,
    dtype: torch.dtype,
) -> torch.Tensor:
    """Normalize any accepted parameter form to a contiguous `(batch_size, P)` table."""
    if isinstance(params, FishParams):
        return fish_table(params, batch_size, dtype)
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
        if name.startswith("_"):  # before __init__ (copy, unpickle): no columns to look in yet
            raise AttributeError(name)
        try:
            return self._columns[name]
        except KeyError:
            raise AttributeError(name) from None

    def __reduce__(self):
        """Pickled and copied as its table; the columns are rebuilt as views of the copy."""
        return ParamView, (self.table,)


__all__ = [
    "PARAM_INDEX",
    "PARAM_NAMES",
    "FishParams",
    "ParamView",
    "SimConfig",
    "fish_table",
    "param_table",
    "stack_params",
]
