"""fishrl/design.py and fishrl/config/design.py: a design builds the fish it says, its numbers are
what the simulator measures, the study's trials re-simulate to their table, and the front is right."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import compose_config

from fishrl.config import FishParams, SimConfig, typed
from fishrl.config.design import DesignConfig, GaitConfig
from fishrl.design import design_job, measure, pareto, study
from fishrl.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
TRIALS = ROOT / "docs" / "design" / "trials.csv"


def test_the_default_design_is_table_1s_fish_and_every_split_keeps_the_body():
    assert DesignConfig().fish(FishParams()) == FishParams()
    for head in (0.0, 0.3, 1.0):
        for body in (0.0, 0.7, 1.0):
            links = DesignConfig(head_share=head, body_share=body).links_cm()
            assert sum(links) == pytest.approx(15.0) and all(3.0 - 1e-9 <= v <= 7.0 + 1e-9 for v in links)
    fish = DesignConfig(k_m_scale=2.0, b_m_scale=0.5, c_m_scale=1.5, supply_v=12.0).fish(FishParams())
    assert (fish.k_m, fish.b_m, fish.c_m, fish.V_max) == pytest.approx((3.3, 0.55, 0.045, 12.0))


@pytest.mark.parametrize(
    "override", ["design.supply_v=30", "design.c_m_scale=3", "design.head_share=-0.1", "gait.settle_s=90"]
)
def test_a_design_out_of_its_ranges_is_refused_naming_the_key(override):
    key = override.split("=")[0]
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        typed(compose_config("design", override), "design")


def test_the_speed_is_what_fishrl_simulate_draws_for_the_same_tail_beat(tmp_path):
    """The tail beat of a design through `fishrl-simulate`'s own path (input=square on u2): its
    displacement from 20 to 60 s over 40 s and the 15 cm body is the design's speed."""
    from fishrl.simulate import run

    design = DesignConfig(head_share=0.8, body_share=0.1, c_m_scale=1.6, supply_v=20.0)
    fish = design.fish(FishParams())
    got = measure([fish], SimConfig(), GaitConfig()).iloc[0]
    fish_overrides = [f"fish.{k}={getattr(fish, k)}" for k in ("l1", "l2", "l3", "c_m", "V_max")]
    square = ["input=square", "input.amplitude=20", "input.period=2", "input.channel=u2", "duration=60"]
    cfg = typed(compose_config("simulate", *fish_overrides, *square, "plot=false"), "simulate")
    table = run(cfg, tmp_path).set_index("t")
    (x0, y0), (x1, y1) = table.loc[20.0, ["x", "y"]], table.iloc[-1][["x", "y"]]
    assert table.index[-1] == pytest.approx(60.0)
    assert got.speed_bl_s == pytest.approx(math.hypot(x1 - x0, y1 - y0) / 40.0 / 15.0, rel=1e-5)
    assert got.speed_bl_s > 0 and got.turn_deg_s > 0 and got.energy_j_per_m > 0


def test_the_energy_is_the_joule_heat_of_the_beat_over_its_distance():
    """A +-V square wave heats one muscle of the tail pair at a time: V^2 / R_m watts throughout,
    so the energy per metre is V^2 / R_m x 40 s over the metres swum."""
    fish = DesignConfig(supply_v=16.0).fish(FishParams())
    got = measure([fish], SimConfig(), GaitConfig()).iloc[0]
    metres = got.speed_bl_s * 15.0 * 40.0 / 100.0
    assert got.energy_j_per_m == pytest.approx(16.0**2 / fish.R_m * 40.0 / metres, rel=1e-6)


def test_measuring_designs_together_gives_each_its_own_numbers():
    """One batch of many designs: each row as if measured alone (the batch shares nothing)."""
    designs = [DesignConfig(), DesignConfig(head_share=1.0, k_m_scale=0.5, supply_v=10.0)]
    fishes = [d.fish(FishParams()) for d in designs]
    together = measure(fishes, SimConfig(), GaitConfig())
    alone = pd.concat([measure([f], SimConfig(), GaitConfig()) for f in fishes], ignore_index=True)
    pd.testing.assert_frame_equal(together, alone, rtol=1e-5)
    assert together.speed_bl_s[0] != pytest.approx(together.speed_bl_s[1], rel=1e-2)


def test_the_front_holds_the_undominated_designs_only():
    frame = pd.DataFrame(
        {
            "speed_bl_s": [0.1, 0.2, 0.2, 0.05],
            "turn_deg_s": [50.0, 40.0, 40.0, 60.0],
            "energy_j_per_m": [10.0, 10.0, 12.0, 20.0],
        }
    )
    assert pareto(frame).tolist() == [True, True, False, True]  # row 2: row 1 is as fast, cheaper


def test_shipped_trials_re_simulate_to_their_table(tmp_path):
    """Three trials of the study in docs/design/trials.csv (the fastest and two others), each
    rebuilt from its knobs by the job the sweep ran: the same numbers as the table."""
    trials = pd.read_csv(TRIALS)
    assert len(trials) >= 200 and trials.pareto.any() and trials.beats_table1.any()
    knobs = [f.name for f in DesignConfig.__dataclass_fields__.values()]
    for i in (int(trials.speed_bl_s.idxmax()), 0, len(trials) // 2):
        row = trials.iloc[i]
        overrides = [f"design.{k}={float(row[k])!r}" for k in knobs]
        objectives = design_job(typed(compose_config("design", *overrides), "design"), tmp_path)
        assert objectives == pytest.approx(tuple(row[["speed_bl_s", "turn_deg_s", "energy_j_per_m"]]), rel=1e-9)
        assert json.loads((tmp_path / "design.json").read_text())["l1"] == pytest.approx(row["l1"])


def test_the_chosen_design_is_on_the_front_and_beats_table_1():
    """conf/fish/design_fast.yaml is the study's fastest design at no more energy per metre than
    Table 1's fish; its fish is that trial's."""
    import yaml

    trials = pd.read_csv(TRIALS)
    table1 = json.loads((ROOT / "docs" / "design" / "table1.json").read_text())
    best = trials[trials.beats_table1].sort_values("speed_bl_s").iloc[-1]
    assert best.speed_bl_s > table1["speed_bl_s"] and best.energy_j_per_m <= table1["energy_j_per_m"]
    chosen = yaml.safe_load((ROOT / "conf" / "fish" / "design_fast.yaml").read_text())
    want = {"l1": best.l1, "l2": best.l2, "l3": best.l3, "k_m": best["fish.k_m"], "b_m": best["fish.b_m"]}
    want.update(c_m=best["fish.c_m"], V_max=best["fish.V_max"])
    assert {k: chosen[k] for k in want} == pytest.approx(want, rel=1e-6)


@pytest.mark.slow
def test_a_small_study_through_the_nsga_ii_sweeper_gathers_every_trial(tmp_path):
    """`fishrl-design -m +tune=design` (Optuna's NSGA-II, three objectives) on 6 trials, then the
    study's table and figure: one row per trial, each the job's design.json."""
    sweep = tmp_path / "sweep"
    cmd = [str(Path(sys.executable).parent / "fishrl-design"), "-m", "+tune=design", f"hydra.sweep.dir={sweep}"]
    cmd += ["hydra.sweeper.n_trials=6", "hydra.sweeper.n_jobs=3", "hydra.sweeper.sampler.population_size=3"]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    frame = study(sweep, tmp_path / "out")
    assert len(frame) == 6 and frame.trial.tolist() == list(range(6))
    assert (tmp_path / "out" / "pareto.png").stat().st_size > 10_000
    written = pd.read_csv(tmp_path / "out" / "trials.csv")
    assert np.allclose(written.speed_bl_s, frame.speed_bl_s) and written.pareto.any()
    assert not (tmp_path / "design.json").exists()  # each job writes into its own folder
