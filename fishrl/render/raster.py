"""Polygon filling: a numba scanline rasterizer (default) and OpenCV's `fillPoly` (reference).

The numba filler samples each pixel centre with the non-zero winding rule, working in the body
frame's centimetres so that reflecting a polygon (y -> -y) reflects its mask exactly. Pixel (i, j)
has centre x = (j + 0.5 - W/2) / rho, y = (H/2 - i - 0.5) / rho: +x is right, +y is up.
"""

from __future__ import annotations

import math

import cv2
import numba
import numpy as np


@numba.njit(cache=True)
def _fill_one(poly, rho, out, winding):
    h, w = out.shape
    winding[:, :] = 0
    n = poly.shape[0]
    for e in range(n):
        xa, ya = poly[e, 0], poly[e, 1]
        xb, yb = poly[(e + 1) % n, 0], poly[(e + 1) % n, 1]
        if ya == yb:
            continue
        direction = 1 if yb > ya else -1
        lo, hi = (ya, yb) if ya < yb else (yb, ya)
        # rows whose centre y_c lies in [lo, hi): y_c = (h/2 - i - 0.5) / rho
        # clamped as floats first: a float beyond int64 has no integer, and numba's cast is undefined
        i_first = max(0, int(math.floor(min(max(h / 2 - 0.5 - hi * rho, -1.0), float(h)))))
        i_last = min(h - 1, int(math.ceil(min(max(h / 2 - 0.5 - lo * rho, -1.0), float(h)))))
        for i in range(i_first, i_last + 1):
            yc = (h / 2 - i - 0.5) / rho
            if yc < lo or yc >= hi:
                continue
            x = xa + (yc - ya) * (xb - xa) / (yb - ya)
            # first column whose centre is at or right of the crossing
            j = int(math.ceil(min(max(x * rho + w / 2 - 0.5, 0.0), float(w))))
            winding[i, j] += direction
    for i in range(h):
        acc = 0
        for j in range(w):
            acc += winding[i, j]
            out[i, j] = 1 if acc != 0 else 0


@numba.njit(cache=True, parallel=True)
def _fill_parallel(polys, rho, out):
    for b in numba.prange(polys.shape[0]):
        winding = np.empty((out.shape[1], out.shape[2] + 1), dtype=np.int32)
        _fill_one(polys[b], rho, out[b], winding)


@numba.njit(cache=True)
def _fill_serial(polys, rho, out):
    winding = np.empty((out.shape[1], out.shape[2] + 1), dtype=np.int32)
    for b in range(polys.shape[0]):
        _fill_one(polys[b], rho, out[b], winding)


def fill_numba(polys: np.ndarray, size: int, rho: float, parallel: bool = False) -> np.ndarray:
    """`(B, M, 2)` polygons in cm -> `(B, size, size)` uint8 masks in {0, 1}."""
    out = np.empty((polys.shape[0], size, size), dtype=np.uint8)
    polys = np.ascontiguousarray(polys, dtype=np.float64)
    (_fill_parallel if parallel else _fill_serial)(polys, float(rho), out)
    return out


def fill_opencv(polys: np.ndarray, size: int, rho: float, shift: int = 8) -> np.ndarray:
    """The same masks with `cv2.fillPoly` (sub-pixel vertices, `shift` fractional bits)."""
    out = np.zeros((polys.shape[0], size, size), dtype=np.uint8)
    scale = float(1 << shift)
    cols = (polys[..., 0] * rho + size / 2 - 0.5) * scale
    rows = (size / 2 - 0.5 - polys[..., 1] * rho) * scale
    pts = np.round(np.stack([cols, rows], -1)).astype(np.int32)
    for b in range(polys.shape[0]):
        cv2.fillPoly(out[b], [pts[b]], 1, lineType=cv2.LINE_8, shift=shift)
    return out


FILLERS = {"numba": fill_numba, "opencv": fill_opencv}
