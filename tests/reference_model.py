"""An independent, literal transcription of the SPEC for one fish (numpy scalars, arccos form).

Written separately from `fishrl.physics` (no shared code) so the tests can check the package
against the SPEC's text, including the arccos -> asin reformulation and the kernel's algebra.
"""

from __future__ import annotations

import math

import numpy as np

TABLE1 = dict(
    l1=5.0,
    l2=5.0,
    l3=5.0,
    M_f=10.0,
    M_x=0.85,
    M_y=1.25,
    J_z=0.0035,
    K_D=0.5,
    K_Da=0.0007,
    K_L=2.17,
    K_j1=0.004,
    K_j2=0.05,
    K_M=0.00105,
    K_M1=0.25,
    K_M2=0.25,
    M_m=0.05,
    R_m=8.0,
    C_th=0.5,
    lam=0.85,
    k_m=1.65,
    b_m=1.1,
    c_m=0.03,
    V_max=25.0,
    eps=0.05,
)


def _angle(d, d_dot, la, lb, eps):
    L = la + lb - abs(d)
    c = (L * L - la * la - lb * lb) / (2 * la * lb)
    mag = math.acos(min(max(c, -1.0), 1.0))
    dmag = L * np.sign(d) * d_dot / (la * lb * math.sqrt(math.sin(mag) ** 2 + eps**2))
    return mag, dmag


def derivative(s, u, p=TABLE1):
    x, y, th, vx, vy, w, a, ad, b, bd, T1, T2, T3, T4 = s
    u1 = min(max(u[0], -p["V_max"]), p["V_max"])
    u2 = min(max(u[1], -p["V_max"]), p["V_max"])
    V = [max(-u1, 0), max(u1, 0), max(-u2, 0), max(u2, 0)]
    T = [T1, T2, T3, T4]
    dT = [(V[i] ** 2 - p["lam"] * p["R_m"] * T[i]) / (p["C_th"] * p["R_m"]) for i in range(4)]
    F = [
        p["c_m"] * T1 - p["k_m"] * a - p["b_m"] * ad,
        p["c_m"] * T2 - p["k_m"] * (-a) - p["b_m"] * (-ad),
        p["c_m"] * T3 - p["k_m"] * b - p["b_m"] * bd,
        p["c_m"] * T4 - p["k_m"] * (-b) - p["b_m"] * (-bd),
    ]
    add = (F[0] - F[1]) / p["M_m"]
    bdd = (F[2] - F[3]) / p["M_m"]
    m1, dm1 = _angle(a, ad, p["l1"], p["l2"], p["eps"])
    m2, dm2 = _angle(b, bd, p["l2"], p["l3"], p["eps"])
    psi1, psi2 = np.sign(a) * m1, -np.sign(b) * m2
    psi1d, psi2d = np.sign(psi1) * dm1, np.sign(psi2) * dm2
    v = math.hypot(vx, vy)
    alpha = math.atan2(vy, vx)
    FD = (p["K_D"] + p["K_Da"] * alpha**2) * v**2
    FL = p["K_L"] * alpha * v**2
    MD = -p["K_M"] * w**2 * np.sign(w)
    FT1 = p["K_j1"] * p["l1"] * psi1d**2
    FT2 = p["K_j2"] * p["l3"] * psi2d**2
    Fx = -FT1 * math.cos(psi1) + FT2 * math.cos(psi2) - FD * math.cos(alpha) + FL * math.sin(alpha)
    Fy = FT1 * math.sin(psi1) + FT2 * math.sin(psi2) - FD * math.sin(alpha) - FL * math.cos(alpha)
    tau = MD + FT1 * p["K_M1"] * math.sin(psi1) + FT2 * p["K_M2"] * math.sin(psi2)
    return np.array(
        [
            vx * math.cos(th) - vy * math.sin(th),
            vx * math.sin(th) + vy * math.cos(th),
            w,
            ((p["M_f"] + p["M_y"]) * vy * w + Fx) / (p["M_f"] + p["M_x"]),
            (-(p["M_f"] + p["M_x"]) * vx * w + Fy) / (p["M_f"] + p["M_y"]),
            tau / p["J_z"],
            ad,
            add,
            bd,
            bdd,
            *dT,
        ]
    )


def joint_angles(s):
    m1, _ = _angle(s[6], s[7], 5.0, 5.0, 0.05)
    m2, _ = _angle(s[8], s[9], 5.0, 5.0, 0.05)
    return np.sign(s[6]) * m1, -np.sign(s[8]) * m2


def rollout_adaptive(actions, t_a=0.5, rtol=1e-10, atol=1e-12):
    """States at the end of each action step from rest, by an adaptive high-accuracy integrator."""
    from scipy.integrate import solve_ivp

    s = np.zeros(14)
    out = []
    for u in actions:
        sol = solve_ivp(lambda t, z, u=u: derivative(z, u), (0.0, t_a), s, method="DOP853", rtol=rtol, atol=atol)
        s = sol.y[:, -1]
        out.append(s.copy())
    return np.array(out)
