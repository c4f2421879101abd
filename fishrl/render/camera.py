"""The overhead camera frame of obs=camera: the fish, its recent path and the heading to hold.

Beyond the paper (its conclusion's "fully image-based state feedback controller"): where obs=pixels
reads theta_error, vx, vy and omega from sensors, obs=camera draws what they measure. The frame is
centred on the fish (link 2's centre) and holds, in one mask:

- the body outline, filled (the rasteriser of the body image, at the camera's `rho`);
- the recent path: the fish's positions at the last `trail_steps` action steps, as 2x2-pixel dots
  (their spacing is the speed, their bend the turning);
- the heading to hold: a ray from the centre along theta* (`ray_cm` long). Every task gives its
  target as theta* (the waypoint's bearing, Eq 23's line heading), so one mark serves all three.

The path and the ray are drawn inverted where they cross the body (exclusive or), so the ray
held straight ahead shows as a dark line through the head rather than vanishing in it.

`frame="ego"` turns the frame with the fish (its head points right: the ray's angle is theta_e);
`frame="world"` keeps north up (the fish is drawn at its heading theta and the ray at theta*).
The env overlays each frame with the one `lag_steps` before as Eq 21 does the body (levels 255 /
128 / 0), so the ray's step between them is the yaw rate.
"""

from __future__ import annotations

import numpy as np

from fishrl.config import CameraConfig
from fishrl.render.raster import fill_numba


def _rotate(xy: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotate `(B, N, 2)` points by `(B,)` angles (rad) about the origin."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    x, y = xy[..., 0], xy[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], -1)


class CameraRenderer:
    """Batched camera masks `(B, size, size)` in {0, 1} (see the module docstring)."""

    def __init__(self, size: int, cfg: CameraConfig) -> None:
        self.size, self.rho, self.frame, self.ray_cm = size, float(cfg.rho), cfg.frame, float(cfg.ray_cm)
        # the ray's samples: every half pixel from the centre to its tip
        self._ray_t = np.linspace(0.0, self.ray_cm, max(2, int(2 * self.ray_cm * self.rho)))

    def masks(self, outline: np.ndarray, theta: np.ndarray, trail: np.ndarray, theta_target: np.ndarray) -> np.ndarray:
        """Masks for `outline` `(B, M, 2)` (cm, body frame), headings `theta` and targets
        `theta_target` `(B,)` (rad), and `trail` `(B, K, 2)`: past positions minus the current one
        (cm, world axes)."""
        theta = np.asarray(theta, np.float64)
        turn = np.zeros_like(theta) if self.frame == "ego" else theta  # body frame -> camera frame
        out = fill_numba(_rotate(np.asarray(outline, np.float64), turn), self.size, self.rho)
        dots = _rotate(np.asarray(trail, np.float64), turn - theta)  # world axes -> camera frame
        ray_angle = np.asarray(theta_target, np.float64) - theta + turn
        ray = self._ray_t[None, :, None] * np.stack([np.cos(ray_angle), np.sin(ray_angle)], -1)[:, None, :]
        marks = np.zeros_like(out)
        self._mark(marks, dots, width=2)
        self._mark(marks, ray, width=1)
        return out ^ marks  # inverted over the body: the ray stays visible through the head

    def _mark(self, out: np.ndarray, xy: np.ndarray, width: int) -> None:
        """Set the `width` x `width` pixels at each point of `xy` `(B, N, 2)` (cm) that is in view;
        pixel (i, j)'s centre is the rasteriser's: x = (j + 0.5 - W/2) / rho, y = (H/2 - i - 0.5) / rho."""
        h = self.size
        col = np.floor(xy[..., 0] * self.rho + h / 2 - (width - 1) / 2).astype(np.int64)
        row = np.floor(h / 2 - xy[..., 1] * self.rho - (width - 1) / 2).astype(np.int64)
        fish = np.broadcast_to(np.arange(len(out))[:, None], col.shape)
        for di in range(width):
            for dj in range(width):
                r, c = row + di, col + dj
                seen = (r >= 0) & (r < h) & (c >= 0) & (c < h)
                out[fish[seen], r[seen], c[seen]] = 1
