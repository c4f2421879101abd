"""Domain randomization: every reset draws each starting fish's parameters anew, log-uniformly
within configured factors of the nominal fish (`env.randomize`, e.g. `env=randomized`), and writes
them into the simulator's per-fish parameter table. The real robot is never exactly Table 1; a
policy trained on a spread of fish should not depend on it being so. Which parameters may be
randomized (not the geometry, V_max, T0, psi_dot_eps: `configs.FIXED_PARAMS`) is checked with the
config.
"""

from __future__ import annotations

import torch

from fishrl.physics.params import PARAM_INDEX


class FishRandomizer:
    """Draws factors in [low, high] (log-uniform: x0.5 and x2 equally likely) for the named
    parameters of the fish being reset and scales the nominal table by them, in place."""

    def __init__(self, table: torch.Tensor, ranges: dict[str, list[float]]) -> None:
        self.table = table  # the simulator's (B, P) table, written in place
        self.nominal = table.clone()
        self.names = tuple(ranges)
        self.columns = [PARAM_INDEX[n] for n in self.names]
        bounds = torch.tensor([ranges[n] for n in self.names], dtype=torch.float64).log()
        self.log_low, self.log_span = bounds[:, 0], bounds[:, 1] - bounds[:, 0]
        self.factors = torch.ones(table.shape[0], len(self.names), dtype=torch.float64)

    def reset(self, mask: torch.Tensor, generator: torch.Generator) -> None:
        """New parameters for the fish in `mask` (B,) bool, drawn from `generator`."""
        idx = mask.nonzero().flatten()
        u = torch.rand(len(idx), len(self.names), generator=generator, dtype=torch.float64)
        factors = (self.log_low + u * self.log_span).exp()
        self.factors[idx] = factors
        cols = torch.tensor(self.columns)
        rows = self.nominal[idx][:, cols].double() * factors
        self.table[idx.unsqueeze(-1), cols] = rows.to(self.table.dtype)

    def info(self) -> dict[str, torch.Tensor]:
        """Each fish's factor per randomized parameter (`info/fish_<name>`, logged as `fish/<name>`)."""
        return {f"fish_{n}": self.factors[:, i].float() for i, n in enumerate(self.names)}
