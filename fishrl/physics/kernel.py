"""Fused CPU kernel: the whole model and integrator compiled with numba, one loop per fish.

Why: the eager torch reference launches ~300 small tensor ops per RK4 step, so a single fish runs
at a few thousand steps/s and even B = 4096 is dominated by op overhead. Here each fish's 50
sub-steps of an action run in registers. The formulas mirror `fishrl.physics.dynamics` line by
line; `tests/test_physics.py` checks that the two agree. The kernel computes in float64 and stores
the state in the precision of the arrays it is given.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from fishrl.physics.params import PARAM_INDEX

_L1, _L2, _L3 = PARAM_INDEX["l1"], PARAM_INDEX["l2"], PARAM_INDEX["l3"]
_MF, _MX, _MY, _JZ = PARAM_INDEX["M_f"], PARAM_INDEX["M_x"], PARAM_INDEX["M_y"], PARAM_INDEX["J_z"]
_KD, _KDA, _KL = PARAM_INDEX["K_D"], PARAM_INDEX["K_Da"], PARAM_INDEX["K_L"]
_KJ1, _KJ2, _KM = PARAM_INDEX["K_j1"], PARAM_INDEX["K_j2"], PARAM_INDEX["K_M"]
_KM1, _KM2 = PARAM_INDEX["K_M1"], PARAM_INDEX["K_M2"]
_MM, _RM, _CTH, _LAM = PARAM_INDEX["M_m"], PARAM_INDEX["R_m"], PARAM_INDEX["C_th"], PARAM_INDEX["lam"]
_KMS, _BM, _CM = PARAM_INDEX["k_m"], PARAM_INDEX["b_m"], PARAM_INDEX["c_m"]
_VMAX, _EPS = PARAM_INDEX["V_max"], PARAM_INDEX["psi_dot_eps"]

# Fast-math without "nnan"/"ninf": NaN and inf still propagate, so the physics guards see them.
_FAST = {"contract", "arcp", "nsz", "afn", "reassoc"}


@numba.njit(cache=True, inline="always", fastmath=_FAST)
def _sign(v):
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


@numba.njit(cache=True, inline="always", fastmath=_FAST)
def _constants(p):
    """Per-fish constants of the derivative, with divisions hoisted out of the time loop."""
    l1, l2, l3 = p[_L1], p[_L2], p[_L3]
    return (
        p[_LAM] * p[_RM],  # 0: lambda R_m
        1.0 / (p[_CTH] * p[_RM]),  # 1: 1 / (C_th R_m)
        p[_CM] / p[_MM],  # 2: c_m / M_m
        2.0 * p[_KMS] / p[_MM],  # 3: 2 k_m / M_m
        2.0 * p[_BM] / p[_MM],  # 4: 2 b_m / M_m
        l1 + l2,  # 5: rest length of pair 1
        1.0 / (2.0 * l1 * l2),  # 6
        1.0 / (l1 * l2),  # 7
        l2 + l3,  # 8: rest length of pair 2
        1.0 / (2.0 * l2 * l3),  # 9
        1.0 / (l2 * l3),  # 10
        p[_EPS] * p[_EPS],  # 11
        p[_KD],  # 12
        p[_KDA],  # 13
        p[_KL],  # 14
        p[_KJ1] * l1,  # 15: thrust gain of j1
        p[_KJ2] * l3,  # 16: thrust gain of j2
        p[_KM],  # 17
        p[_KM1],  # 18
        p[_KM2],  # 19
        p[_MF] + p[_MX],  # 20: M_f + M_x
        p[_MF] + p[_MY],  # 21: M_f + M_y
        1.0 / (p[_MF] + p[_MX]),  # 22
        1.0 / (p[_MF] + p[_MY]),  # 23
        1.0 / p[_JZ],  # 24
    )


@numba.njit(cache=True, inline="always", fastmath=_FAST)
def _joint(d, d_dot, rest, inv_2lalb, inv_lalb, eps_sq):
    """(cos psi, sin|psi|, d|psi|/dt) of one joint, as `geometry._joint` but without inverse trig.

    The derivative only needs cos and sin of psi, which the law of cosines gives directly:
    cos|psi| = c and sin|psi| = sqrt(1 - c^2).
    """
    mag = abs(d)
    one_minus_c = min(max(mag * (2.0 * rest - mag) * inv_2lalb, 0.0), 2.0)
    sin_sq = one_minus_c * (2.0 - one_minus_c)
    abs_rate = (rest - mag) * _sign(d) * d_dot * inv_lalb / math.sqrt(sin_sq + eps_sq)
    return 1.0 - one_minus_c, math.sqrt(sin_sq), abs_rate


@numba.njit(cache=True, inline="always", fastmath=_FAST)
def _derivative(s, v1, v2, v3, v4, c, use_atan2, out):
    """d(state)/dt of one fish into `out`, as `dynamics.state_derivative` (c = `_constants`)."""
    theta, vx, vy, om = s[2], s[3], s[4], s[5]
    a, a_dot, b, b_dot = s[6], s[7], s[8], s[9]
    t1, t2, t3, t4 = s[10], s[11], s[12], s[13]
    # muscles (Eqs 4-7): (F_pos - F_neg) / M_m with dL_neg = -dL_pos
    a_ddot = c[2] * (t1 - t2) - c[3] * a - c[4] * a_dot
    b_ddot = c[2] * (t3 - t4) - c[3] * b - c[4] * b_dot
    # geometry (Eqs 1-3, 17-18)
    cos1, abs_sin1, rate1 = _joint(a, a_dot, c[5], c[6], c[7], c[11])
    cos2, abs_sin2, rate2 = _joint(b, b_dot, c[8], c[9], c[10], c[11])
    sign1, sign2 = _sign(a), -_sign(b)
    sin1, sin2, psi1_dot, psi2_dot = sign1 * abs_sin1, sign2 * abs_sin2, sign1 * rate1, sign2 * rate2
    # hydrodynamics (Eqs 9-16); cos/sin of alpha = atan2(vy, vx) are vx/v, vy/v (1, 0 at rest)
    speed_sq = vx * vx + vy * vy
    if use_atan2:
        alpha = math.atan2(vy, vx)
        speed = math.sqrt(speed_sq)
        if speed > 0.0:
            inv_speed = 1.0 / speed
            cos_a, sin_a = vx * inv_speed, vy * inv_speed
        else:
            cos_a, sin_a = 1.0, 0.0
    else:  # the paper's literal arctan of the ratio (ablation)
        if vx != 0.0:
            alpha = math.atan(vy / vx)
        else:
            alpha = _sign(vy) * (0.5 * math.pi)
        cos_a, sin_a = math.cos(alpha), math.sin(alpha)
    drag = (c[12] + c[13] * alpha * alpha) * speed_sq
    lift = c[14] * alpha * speed_sq
    thrust1 = c[15] * psi1_dot * psi1_dot
    thrust2 = c[16] * psi2_dot * psi2_dot
    fx = -thrust1 * cos1 + thrust2 * cos2 - drag * cos_a + lift * sin_a
    fy = thrust1 * sin1 + thrust2 * sin2 - drag * sin_a - lift * cos_a
    tau = -c[17] * om * abs(om) + thrust1 * c[18] * sin1 + thrust2 * c[19] * sin2
    # rigid body (Eq 8)
    cos_t, sin_t = math.cos(theta), math.sin(theta)
    out[0] = vx * cos_t - vy * sin_t
    out[1] = vx * sin_t + vy * cos_t
    out[2] = om
    out[3] = (c[21] * vy * om + fx) * c[22]
    out[4] = (-c[20] * vx * om + fy) * c[23]
    out[5] = tau * c[24]
    out[6] = a_dot
    out[7] = a_ddot
    out[8] = b_dot
    out[9] = b_ddot
    lam_r, inv_cr = c[0], c[1]
    out[10] = (v1 * v1 - lam_r * t1) * inv_cr
    out[11] = (v2 * v2 - lam_r * t2) * inv_cr
    out[12] = (v3 * v3 - lam_r * t3) * inv_cr
    out[13] = (v4 * v4 - lam_r * t4) * inv_cr


@numba.njit(cache=True, fastmath=_FAST)
def _advance_fish(i, state, action, params, n_steps, dt, use_rk4, use_atan2, per_muscle, traj):
    """Advance fish i by n_steps under its held action; write each step into traj if it has rows."""
    p = params[i]
    c = _constants(p)
    vmax = p[_VMAX]
    u1 = min(max(action[i, 0], -vmax), vmax)
    u2 = min(max(action[i, 1], -vmax), vmax)
    v1, v2, v3, v4 = max(-u1, 0.0), max(u1, 0.0), max(-u2, 0.0), max(u2, 0.0)
    if not per_muscle:  # the paper's literal u_pair^2 heats both muscles of a pair (ablation)
        v1 = v2 = abs(u1)
        v3 = v4 = abs(u2)
    s = np.empty(14)
    tmp = np.empty(14)
    k1 = np.empty(14)
    k2 = np.empty(14)
    k3 = np.empty(14)
    k4 = np.empty(14)
    for j in range(14):
        s[j] = state[i, j]
    record = traj.shape[0] > 0
    half = 0.5 * dt
    sixth = dt / 6.0
    for step in range(n_steps):
        _derivative(s, v1, v2, v3, v4, c, use_atan2, k1)
        if use_rk4:
            for j in range(14):
                tmp[j] = s[j] + half * k1[j]
            _derivative(tmp, v1, v2, v3, v4, c, use_atan2, k2)
            for j in range(14):
                tmp[j] = s[j] + half * k2[j]
            _derivative(tmp, v1, v2, v3, v4, c, use_atan2, k3)
            for j in range(14):
                tmp[j] = s[j] + dt * k3[j]
            _derivative(tmp, v1, v2, v3, v4, c, use_atan2, k4)
            for j in range(14):
                s[j] = s[j] + sixth * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
        else:
            for j in range(14):
                s[j] = s[j] + dt * k1[j]
        if record:
            for j in range(14):
                traj[step, i, j] = s[j]
    for j in range(14):
        state[i, j] = s[j]


@numba.njit(cache=True, fastmath=_FAST)
def advance_serial(state, action, params, n_steps, dt, use_rk4, use_atan2, per_muscle, traj):
    for i in range(state.shape[0]):
        _advance_fish(i, state, action, params, n_steps, dt, use_rk4, use_atan2, per_muscle, traj)


@numba.njit(cache=True, parallel=True, fastmath=_FAST)
def advance_parallel(state, action, params, n_steps, dt, use_rk4, use_atan2, per_muscle, traj):
    for i in numba.prange(state.shape[0]):
        _advance_fish(i, state, action, params, n_steps, dt, use_rk4, use_atan2, per_muscle, traj)
