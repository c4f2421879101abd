"""Body-curvature images (Eqs 19-21): the mask Phi(psi1, psi2) and the overlaid observation z(t).

z(t) = clip(|4 Phi(t) - Phi(t - t_o)| / 2, 0, 1) is 1 on the current body, 0.5 where only the
previous body was, 0 elsewhere. Stored as uint8 levels 255 / 128 / 0 (z = pixels / 255).
"""

from __future__ import annotations

import numpy as np
import torch

from fishrl.config import RenderConfig
from fishrl.render.outline import body_outline
from fishrl.render.raster import FILLERS

LEVEL_BODY, LEVEL_PREVIOUS, LEVEL_BACKGROUND = 255, 128, 0


class BodyRenderer:
    """Batched masks of the fish body from its joint angles and link lengths."""

    def __init__(self, cfg: RenderConfig | None = None) -> None:
        self.cfg = cfg or RenderConfig()
        self._fill = FILLERS[self.cfg.filler]

    def polygons(self, psi1, psi2, l1=5.0, l2=5.0, l3=5.0) -> np.ndarray:
        """`(B, M, 2)` outline polygons (cm, body frame); angles in rad, lengths in cm."""
        return body_outline(_numpy(psi1), _numpy(psi2), _numpy(l1), _numpy(l2), _numpy(l3), self.cfg.shape)

    def masks(self, psi1, psi2, l1=5.0, l2=5.0, l3=5.0) -> np.ndarray:
        """`(B, size, size)` uint8 masks Phi in {0, 1}."""
        return self.fill(self.polygons(psi1, psi2, l1, l2, l3))

    def fill(self, polys: np.ndarray) -> np.ndarray:
        """`(B, size, size)` uint8 masks of `(B, M, 2)` outline polygons (`polygons`), which an env
        also draws its camera frame from."""
        if self.cfg.filler == "numba":
            return self._fill(polys, self.cfg.size, self.cfg.rho, len(polys) >= self.cfg.parallel_min_batch)
        return self._fill(polys, self.cfg.size, self.cfg.rho)


def _numpy(v) -> np.ndarray:
    return v.detach().cpu().numpy() if isinstance(v, torch.Tensor) else np.asarray(v)


def overlay(current: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Eq 21 on uint8 masks in {0, 1}: levels 255 (current body), 128 (previous only), 0."""
    out = np.where(current.astype(bool), np.uint8(LEVEL_BODY), np.uint8(LEVEL_BACKGROUND))
    out[(previous.astype(bool)) & ~current.astype(bool)] = LEVEL_PREVIOUS
    return out


def overlay_float(current: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Eq 21 literally, in floats: clip(|4 Phi(t) - Phi(t - t_o)| / 2, 0, 1) (for tests)."""
    return np.clip(0.5 * np.abs(4.0 * current.astype(np.float64) - previous.astype(np.float64)), 0.0, 1.0)
