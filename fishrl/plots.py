"""Plots of single runs (headless: the Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402


def plot_trajectory(table: pd.DataFrame, path: str | Path) -> Path:
    """Path, joint angles, yaw and inputs of a `fishrl-simulate` table, in one PNG."""
    path = Path(path)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    ax = axes[0, 0]
    ax.plot(table.x, table.y, lw=1.2)
    ax.plot(table.x.iloc[0], table.y.iloc[0], "go", label="start")
    ax.plot(table.x.iloc[-1], table.y.iloc[-1], "rs", label="end")
    ax.set(xlabel="x (cm)", ylabel="y (cm)", title="path")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    ax = axes[0, 1]
    ax.plot(table.t, np.degrees(table.psi1), label=r"$\psi_{j1}$ (head)")
    ax.plot(table.t, np.degrees(table.psi2), label=r"$\psi_{j2}$ (tail)")
    ax.set(xlabel="t (s)", ylabel="joint angle (deg)", title="body curvature")
    ax.legend(loc="best", fontsize=8)
    ax = axes[1, 0]
    ax.plot(table.t, np.degrees(table.theta))
    ax.set(xlabel="t (s)", ylabel=r"$\theta$ (deg)", title="yaw (unwrapped)")
    ax = axes[1, 1]
    ax.step(table.t, table.u1, where="post", label="$u_1$")
    ax.step(table.t, table.u2, where="post", label="$u_2$")
    ax.set(xlabel="t (s)", ylabel="input (V)", title="inputs")
    ax.legend(loc="best", fontsize=8)
    for a in axes.flat:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
