"""`fishrl-simulate`: config composition, the CSV contract, zero-order hold of file inputs, errors."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from fishrl.errors import ConfigError, PhysicsError
from fishrl.simulate import CSV_COLUMNS, run

import reference_model as ref

CONF = str(Path(__file__).resolve().parents[1] / "conf")
EXPECTED_COLUMNS = (
    "t,x,y,theta,vx,vy,omega,dL1,dL1_dot,dL3,dL3_dot,dT1,dT2,dT3,dT4,psi1,psi2,psi1_dot,psi2_dot,u1,u2"
).split(",")


def simulate_cfg(*overrides: str):
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose("simulate", overrides=list(overrides))


def test_csv_columns_are_the_contract():
    assert list(CSV_COLUMNS) == EXPECTED_COLUMNS


@pytest.mark.parametrize("signal", ["step", "square", "sine"])
def test_every_input_composes_and_runs(tmp_path, signal):
    out = tmp_path / "T.csv"
    table = run(simulate_cfg(f"input={signal}", "duration=2", f"out={out}"))
    written = pd.read_csv(out)
    assert list(written.columns) == EXPECTED_COLUMNS
    assert len(written) == 201 and written.t.iloc[0] == 0.0 and written.t.iloc[-1] == pytest.approx(2.0)
    np.testing.assert_allclose(np.diff(written.t), 0.01, atol=1e-9)
    assert (tmp_path / "T.png").stat().st_size > 10_000
    assert np.isfinite(table.to_numpy()).all()
    assert written.psi2.abs().max() > 0  # the inputs move the tail


def test_file_input_zero_order_hold_and_agreement(tmp_path):
    rng = np.random.default_rng(11)
    t = np.arange(0, 20, 0.5)
    u = pd.DataFrame({"t": t, "u1": rng.uniform(-25, 25, len(t)), "u2": rng.uniform(-25, 25, len(t))})
    u.to_csv(tmp_path / "U.csv", index=False)
    out = tmp_path / "T.csv"
    table = run(
        simulate_cfg("input=file", f"input.path={tmp_path / 'U.csv'}", "duration=20", "precision=float64", f"out={out}")
    )
    assert len(table) == 2001
    # each row's input is the file's row at or before it (held for t_a = 0.5 s = 50 steps)
    for k in [0, 1, 49, 50, 51, 1234, 1999]:
        src = u.iloc[k // 50]
        assert table.u1.iloc[k] == pytest.approx(src.u1) and table.u2.iloc[k] == pytest.approx(src.u2)
    # against the independent transcription, at the end of every action step
    expected = ref.rollout_adaptive(u[["u1", "u2"]].to_numpy())
    got = table.iloc[50::50]
    assert np.abs(expected[:, 10:] - got[["dT1", "dT2", "dT3", "dT4"]].to_numpy()).max() < 0.02
    assert np.abs(expected[:, :2] - got[["x", "y"]].to_numpy()).max() < 0.15
    psi = np.array([ref.joint_angles(s) for s in expected])
    assert np.degrees(np.abs(psi - got[["psi1", "psi2"]].to_numpy())).max() < 0.05


def test_sparse_file_rows_hold_until_the_next(tmp_path):
    pd.DataFrame({"t": [1.0, 3.0], "u1": [5.0, -7.0], "u2": [40.0, 0.0]}).to_csv(tmp_path / "U.csv", index=False)
    table = run(
        simulate_cfg(
            "input=file",
            f"input.path={tmp_path / 'U.csv'}",
            "duration=5",
            f"out={tmp_path / 'T.csv'}",
            "plot=false",
        )
    )
    at = table.set_index(table.t.round(2))
    assert at.loc[0.99, "u1"] == 0.0 and at.loc[1.0, "u1"] == 5.0 and at.loc[2.99, "u1"] == 5.0
    assert at.loc[1.5, "u2"] == 25.0  # clipped at V_max
    assert at.loc[3.0, "u1"] == -7.0 and at.loc[5.0, "u1"] == -7.0


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("t,u1,u2\n0.0,1,2\n0.3,1,2\n", "not a multiple of t_a"),
        ("t,u1\n0.0,1\n", "lacks column"),
        ("t,u1,u2\n1.0,1,2\n0.5,1,2\n", "strictly increasing"),
    ],
)
def test_bad_input_files_are_refused(tmp_path, content, message):
    (tmp_path / "U.csv").write_text(content)
    with pytest.raises(ConfigError, match=message):
        run(simulate_cfg("input=file", f"input.path={tmp_path / 'U.csv'}", "duration=1", f"out={tmp_path / 'T.csv'}"))


def test_missing_file_and_bad_values(tmp_path):
    with pytest.raises(ConfigError, match="is not a file"):
        run(simulate_cfg("input=file", f"input.path={tmp_path / 'nope.csv'}", f"out={tmp_path / 'T.csv'}"))
    with pytest.raises(ConfigError, match="fish.M_f"):
        run(simulate_cfg("fish.M_f=-1", "duration=1", f"out={tmp_path / 'T.csv'}"))
    with pytest.raises(ConfigError, match="does not divide"):
        run(simulate_cfg("sim.t_s=0.03", "duration=0.9", f"out={tmp_path / 'T.csv'}"))
    with pytest.raises(ConfigError, match="unknown key 'fish.Mf'"):
        run(simulate_cfg("+fish.Mf=3", "duration=1", f"out={tmp_path / 'T.csv'}"))
    with pytest.raises(ConfigError, match="not a multiple of sim.t_s"):
        run(simulate_cfg("duration=1.005", f"out={tmp_path / 'T.csv'}"))


def test_physics_failure_keeps_rows_already_computed(tmp_path):
    out = tmp_path / "T.csv"
    with pytest.raises(PhysicsError, match="rows before it were written"):
        run(simulate_cfg("fish.J_z=1e-35", "fish.K_M=0", "input=square", "duration=20", f"out={out}"))
    kept = pd.read_csv(out)
    assert len(kept) > 1 and list(kept.columns) == EXPECTED_COLUMNS


def test_console_script_end_to_end(tmp_path):
    out = tmp_path / "T.csv"
    exe = Path(sys.executable).with_name("fishrl-simulate")
    result = subprocess.run(
        [
            str(exe),
            "input=square",
            "input.one_sided=true",
            "input.amplitude=10",
            "duration=20",
            f"out={out}",
            f"hydra.run.dir={tmp_path / 'run'}",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    table = pd.read_csv(out)
    assert 150 < abs(math.degrees(table.theta.iloc[-1])) < 220
    assert (tmp_path / "run" / ".hydra" / "config.yaml").exists()


def test_render_writes_animation_and_contact_sheet(tmp_path):
    import imageio.v3 as iio

    out = tmp_path / "T.csv"
    run(simulate_cfg("input=sine", "duration=5", f"out={out}", "render=true"))
    frames = iio.imread(tmp_path / "T_animation.gif")
    assert frames.shape[0] == 11 and frames.shape[1:] == (256, 512, 3)  # one frame per action step
    assert frames[0].std() > 0 and not np.array_equal(frames[0], frames[-1])
    assert (tmp_path / "T_observations.png").stat().st_size > 2000


def test_curvature_gallery(tmp_path):
    import cv2

    from fishrl.render.animation import curvature_gallery

    img = cv2.imread(str(curvature_gallery(tmp_path / "g.png")), cv2.IMREAD_GRAYSCALE)
    assert img.shape[0] > 5 * 256 and set(np.unique(img)) >= {0, 128, 255}
