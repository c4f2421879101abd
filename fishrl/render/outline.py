"""The fish's body outline in its body frame (Eqs 19-20, our smooth reading).

Link 2 lies on the x axis centred at the origin, the head link points to +x, the tail link to -x
(the paper's vertex vector X_i, Y_i). Around the 4 link vertices we place offset points: a station
at each vertex and at each link's middle, on both sides, with half-widths that are wide at head and
body and thin at the tail, plus a nose and a tail-fin point. A closed (periodic) cubic spline
through these K control points is sampled at M points; with K and M fixed it is one `(M, K)`
matrix, so a batch's outlines are one matrix product.

Exact mirror symmetry (psi -> -psi gives y -> -y) holds by construction: each outline is computed
for the canonical sign (psi2 >= 0, or psi1 >= 0 when psi2 = 0) and reflected back.
"""

from __future__ import annotations

import functools

import numpy as np

from fishrl.config import BodyShape

N_STATIONS = 7
N_CONTROL = 2 * N_STATIONS + 2  # tail fin, upper stations, nose, lower stations


@functools.cache
def periodic_spline_matrix(n_control: int, n_points: int) -> np.ndarray:
    """`(n_points, n_control)` matrix W: a closed interpolating cubic spline through control points
    p (uniform parameter) sampled at n_points evenly spaced parameters is W @ p."""
    if n_points % n_control:
        raise ValueError(f"points ({n_points}) must be a multiple of the control points ({n_control}).")
    k = n_control
    eye = np.eye(k)
    a = 4 * eye + np.roll(eye, 1, axis=1) + np.roll(eye, -1, axis=1)  # M_{k-1} + 4 M_k + M_{k+1}
    d = 6 * (np.roll(eye, 1, axis=1) - 2 * eye + np.roll(eye, -1, axis=1))  # = 6 (p_{k+1} - 2p_k + p_{k-1})
    second = np.linalg.solve(a, d)  # second derivatives as a linear map of p
    per = n_points // k
    rows = []
    for seg in range(k):
        nxt = (seg + 1) % k
        for j in range(per):
            u = j / per
            w = np.zeros(k)
            w[seg] += 1 - u
            w[nxt] += u
            w += ((1 - u) ** 3 - (1 - u)) / 6 * second[seg] + (u**3 - u) / 6 * second[nxt]
            rows.append(w)
    return np.array(rows)


def link_vertices(psi1, psi2, l1, l2, l3) -> np.ndarray:
    """`(B, 4, 2)` vertices: tail tip, tail joint j2, head joint j1, head tip (cm, body frame)."""
    half = 0.5 * l2
    zero = np.zeros_like(psi1)
    tail_tip = np.stack([-half - l3 * np.cos(psi2), l3 * np.sin(psi2)], -1)
    head_tip = np.stack([half + l1 * np.cos(psi1), l1 * np.sin(psi1)], -1)
    return np.stack([tail_tip, np.stack([-half, zero], -1), np.stack([half, zero], -1), head_tip], 1)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _left_normal(t: np.ndarray) -> np.ndarray:
    return np.stack([-t[..., 1], t[..., 0]], -1)


def control_points(vertices: np.ndarray, shape: BodyShape) -> np.ndarray:
    """`(B, K, 2)` offset points around the links, going tail fin -> upper side -> nose -> lower."""
    p1, p2, p3, p4 = (vertices[:, i] for i in range(4))
    t_tail, t_body, t_head = _unit(p2 - p1), _unit(p3 - p2), _unit(p4 - p3)  # tail -> head
    n_tail, n_body, n_head = _left_normal(t_tail), _left_normal(t_body), _left_normal(t_head)
    n_j2, n_j1 = _unit(n_tail + n_body), _unit(n_body + n_head)  # bisectors at the joints
    centres = np.stack([p1, 0.5 * (p1 + p2), p2, 0.5 * (p2 + p3), p3, 0.5 * (p3 + p4), p4], 1)
    normals = np.stack([n_tail, n_tail, n_j2, n_body, n_j1, n_head, n_head], 1)
    widths = np.asarray(shape.widths).reshape(1, -1, 1)
    upper = centres + widths * normals
    lower = centres - widths * normals
    fin = (p1 - shape.tail_fin * t_tail)[:, None]
    nose = (p4 + shape.nose * t_head)[:, None]
    return np.concatenate([fin, upper, nose, lower[:, ::-1]], 1)


def body_outline(psi1, psi2, l1, l2, l3, shape: BodyShape) -> np.ndarray:
    """`(B, M, 2)` closed outline polygons (cm, body frame), exactly mirror-symmetric in psi.

    Angles `(B,)` in rad, link lengths `(B,)` or scalars in cm; float64 numpy arrays.
    """
    psi1, psi2 = np.asarray(psi1, np.float64).reshape(-1), np.asarray(psi2, np.float64).reshape(-1)
    l1, l2, l3 = (np.broadcast_to(np.asarray(v, np.float64), psi1.shape) for v in (l1, l2, l3))
    sign = np.where((psi2 < 0) | ((psi2 == 0) & (psi1 < 0)), -1.0, 1.0)
    ctrl = control_points(link_vertices(sign * psi1, sign * psi2, l1, l2, l3), shape)
    outline = np.matmul(periodic_spline_matrix(N_CONTROL, shape.points), ctrl)  # (M, K) @ (B, K, 2)
    outline[..., 1] *= sign[:, None]
    return outline
