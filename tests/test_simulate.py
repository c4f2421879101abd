"""`fishrl-simulate`: config composition, the CSV contract, zero-order hold of file inputs, errors."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import compose_config

import fishrl.simulate as simulate_module
from fishrl.cli import check_before_run
from fishrl.config import typed
from fishrl.errors import ConfigError, PhysicsError
from fishrl.simulate import CSV_COLUMNS, run

import reference_model as ref

CONF = str(Path(__file__).resolve().parents[1] / "conf")
EXPECTED_COLUMNS = (
    "t,x,y,theta,vx,vy,omega,dL1,dL1_dot,dL3,dL3_dot,dT1,dT2,dT3,dT4,psi1,psi2,psi1_dot,psi2_dot,u1,u2"
).split(",")


def simulate_cfg(*overrides: str):
    return compose_config("simulate", *overrides)


def test_csv_columns_are_the_contract():
    assert list(CSV_COLUMNS) == EXPECTED_COLUMNS


@pytest.mark.slow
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


@pytest.mark.slow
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
        ("t,u1,u2\n0.0,inf,2\n", "data row 1, column u1 = 'inf' is not a finite number"),
        ("t,u1,u2\n0.0,1,2\n0.5,1,-inf\n", "data row 2, column u2 = '-inf' is not a finite number"),
        ("t,u1,u2\n0.0,1e400,2\n", "column u1 = '1e400' is not a finite number"),
        ("t,u1,u2\n0.0,1,2\ninf,1,2\n", "data row 2, column t = 'inf'"),
        ("t,u1,u2\n0.0,nan,2\n", "column u1 = 'nan' is not a finite number"),
        ("t,u1,u2\n0.0,abc,2\n", "column u1 = 'abc' is not a finite number"),
        ("t,u1,u2\n0.0,,2\n", "data row 1, column u1 is empty"),
        ("", "is empty; it needs the header"),
        ("t,u1,u2\n", "has a header but no rows"),
        ("t,u1,u2\n0.0,1,2\n0.5,1,2,3\n", "is not a well-formed CSV"),
        ("t,u1,u2\n\0\x01\x02", "is a binary file"),
        (b"t,u1,u2\n0.0,\xff\xfe,2\n", "is not UTF-8 text"),
    ],
)
def test_bad_input_files_are_refused(tmp_path, content, message):
    csv = tmp_path / "U.csv"
    csv.write_bytes(content) if isinstance(content, bytes) else csv.write_text(content)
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
    with pytest.raises(ConfigError, match=r"input signal \(SquareInput\) is not finite at t = 0 s"):
        run(simulate_cfg("input=square", "input.amplitude=nan", "duration=1", f"out={tmp_path / 'T.csv'}"))


def test_physics_failure_keeps_rows_already_computed(tmp_path):
    out = tmp_path / "T.csv"
    with pytest.raises(PhysicsError, match="rows before it were written"):
        run(simulate_cfg("fish.J_z=1e-35", "fish.K_M=0", "input=square", "duration=20", f"out={out}"))
    kept = pd.read_csv(out)
    assert len(kept) > 1 and list(kept.columns) == EXPECTED_COLUMNS


@pytest.mark.slow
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
        timeout=900,
    )
    assert result.returncode == 0, result.stderr
    table = pd.read_csv(out)
    assert 150 < abs(math.degrees(table.theta.iloc[-1])) < 220
    assert (tmp_path / "run" / ".hydra" / "config.yaml").exists()


@pytest.mark.slow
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


def test_a_long_run_streams_in_chunks_to_the_same_csv_and_plots_every_kth_row(tmp_path, monkeypatch):
    whole, chunked = tmp_path / "whole.csv", tmp_path / "chunked.csv"
    args = ("input=square", "input.one_sided=true", "duration=7", "plot=false")
    run(simulate_cfg(*args, f"out={whole}"))
    monkeypatch.setattr(simulate_module, "CHUNK_ACTIONS", 3)  # 150 rows a chunk: 5 chunks, the last short
    monkeypatch.setattr(simulate_module, "PLOT_ROWS", 100)
    table = run(simulate_cfg(*args, f"out={chunked}"))
    assert chunked.read_bytes() == whole.read_bytes()
    full = pd.read_csv(whole)
    stride = math.ceil(len(full) / 100)
    expect = full.iloc[sorted({*range(0, len(full), stride), len(full) - 1})].reset_index(drop=True)
    pd.testing.assert_frame_equal(table, expect)


def test_a_fault_in_a_later_chunk_names_its_time_and_keeps_every_row_before_it(tmp_path, monkeypatch):
    monkeypatch.setattr(simulate_module, "CHUNK_ACTIONS", 2)
    out, signal = tmp_path / "T.csv", tmp_path / "U.csv"
    signal.write_text("t,u1,u2\n0,0,0\n3.0,0,25\n")  # at rest until t = 3 s, then a stroke
    with pytest.raises(PhysicsError, match="rows before it were written") as err:
        run(
            simulate_cfg(
                "fish.J_z=1e-35", "fish.K_M=0", "input=file", f"input.path={signal}", "duration=20", f"out={out}"
            )
        )
    kept = pd.read_csv(out)
    t_fault = float(re.search(r"by t = ([0-9.]+)", str(err.value)).group(1))
    assert kept.t.iloc[-1] > 3.0 and kept.t.is_monotonic_increasing and not kept.t.duplicated().any()
    assert t_fault == pytest.approx(kept.t.iloc[-1], abs=0.51)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (("duration=1e9",), r"is 100,000,000,001 rows, a CSV of up to 5.26e\+04 GB, and .* GB free"),
        (("duration=1e4", "render=true"), "render=true draws every action step and is limited to 200,000 rows"),
        (("duration=inf",), "duration = inf must be a"),
    ],
)
def test_outputs_that_cannot_fit_are_refused_before_any_work(tmp_path, overrides, message):
    out = tmp_path / "T.csv"
    with pytest.raises(ConfigError, match=message):
        run(simulate_cfg(*overrides, f"out={out}"))
    assert not out.exists()


def test_a_table_that_cannot_fit_in_memory_is_refused():
    from fishrl.config import FishParams, SimConfig
    from fishrl.inputs import StepInput

    with pytest.raises(ConfigError, match="GiB in memory, more than the .* GiB free; give out="):
        simulate_module.simulate(FishParams(), SimConfig(), StepInput(), 1e9, out=None)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (("out=T.png",), r"out = 'T.png' is the CSV's path .* give a .csv name"),
        (("pose=[nan,0,0]",), r"pose = \[nan, 0.0, 0.0\] must hold finite numbers"),
    ],
)
def test_an_output_the_plot_would_overwrite_and_a_nan_pose_are_refused_before_any_work(overrides, message):
    with pytest.raises(ConfigError, match=message):
        typed(simulate_cfg(*overrides), "simulate")


def test_the_disk_check_bounds_the_widest_rows_not_the_average(tmp_path, monkeypatch):
    """A two-channel sine writes ~335 B a row; a disk with 320 B a row free must be refused before
    the run, not filled at t = 852 s of 1000."""
    from fishrl.config import SimConfig

    rows = 100_001
    monkeypatch.setattr(simulate_module, "free_bytes", lambda path: (tmp_path, rows * 320))
    with pytest.raises(ConfigError, match="a CSV of up to"):
        simulate_module.check_size(rows, SimConfig(), 1000.0, tmp_path / "T.csv", render=False)
    widest = ",".join(["-1.2345678901234567e-05"] * len(CSV_COLUMNS)) + "\n"
    assert len(widest) <= simulate_module.CSV_BYTES_PER_ROW


def test_an_input_file_that_does_not_exist_is_refused_before_the_run_folder(tmp_path, capsys):

    run_dir = tmp_path / "run"
    with pytest.raises(SystemExit) as info:
        check_before_run("simulate", ["input=file", f"input.path={tmp_path / 'nope.csv'}", f"hydra.run.dir={run_dir}"])
    assert info.value.code == 2 and "nope.csv' is not a file" in capsys.readouterr().err
    assert not run_dir.exists()


def test_simulate_refuses_an_unwritable_out_before_simulating(tmp_path, monkeypatch):
    import fishrl.simulate as simulate

    blocker = tmp_path / "a_file"  # a file where a folder would have to be (root may write anywhere)
    blocker.write_text("x")
    cfg = compose_config("simulate", f"out={blocker / 'deeper' / 'x.csv'}", "duration=1000")
    monkeypatch.setattr(simulate, "FishSimulator", lambda *a, **k: pytest.fail("simulated before refusing"))
    with pytest.raises(ConfigError, match="cannot write there"):
        simulate.run(cfg, tmp_path)  # refused before 1000 s of physics, not after
