"""fishrl.figures: what a result folder says never becomes a path, a bad one is named, and a
figure is written whole or not at all."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import forkcli
import matplotlib.figure
import numpy as np
import pandas as pd
import pytest
from conftest import compose_config

from fishrl.errors import RunFileError
from fishrl.eval_cli import run_eval
from fishrl.figures import load_results, make_figures


@pytest.fixture(scope="module")
def result(tmp_path_factory) -> Path:
    """The baseline's yaw manoeuvre, as fishrl-eval writes it (a few seconds)."""
    d = tmp_path_factory.mktemp("result") / "man"
    run_eval(compose_config("evaluate", "policy=baseline", "eval=yaw_manoeuvre", "eval.duration_s=20"), d)
    return d


def _copy(result: Path, to: Path) -> Path:
    to.mkdir(parents=True)
    for f in result.iterdir():
        if f.is_file():
            (to / f.name).write_bytes(f.read_bytes())
    return to


def test_a_label_that_reads_as_a_path_names_a_table_inside_the_output_folder(result, tmp_path):
    crafted = _copy(result, tmp_path / "crafted")
    meta = json.loads((crafted / "eval_meta.json").read_text())
    (crafted / "eval_meta.json").write_text(json.dumps({**meta, "policy": "../../../escaped"}))
    out = tmp_path / "deep" / "er" / "figs"
    written = make_figures([crafted], out)
    tables = [p for p in written if p.suffix == ".csv"]
    assert [p.parent for p in tables] == [out / "tables"] and tables[0].name == "_.._.._escaped_yaw_manoeuvre.csv"
    assert [p for p in tmp_path.rglob("*escaped*")] == tables  # nothing anywhere else


@pytest.mark.parametrize(
    "damage, said",
    [
        (lambda d: (d / "eval_meta.json").write_text("[]"), "TypeError"),
        (lambda d: (d / "eval_meta.json").write_text('{"policy": "x"}'), "KeyError"),
        (lambda d: (d / "eval_meta.json").write_text('{"suite": "yaw_'), "JSONDecodeError"),
        (
            lambda d: (d / "eval_meta.json").write_text('{"suite": "../../x", "policy": "x"}'),
            "ValueError: suite '../../x'",
        ),
        (lambda d: (d / "yaw_manoeuvre.csv").write_text(""), "EmptyDataError"),
        (lambda d: ((d / "yaw_manoeuvre.csv").unlink(), (d / "yaw_manoeuvre.csv").mkdir()), "IsADirectoryError"),
    ],
    ids=["a_list", "no_suite", "torn", "a_suite_path", "empty_csv", "a_folder_for_the_csv"],
)
def test_a_bad_result_folder_is_named_not_a_traceback(result, tmp_path, damage, said):
    bad = _copy(result, tmp_path / "bad")
    damage(bad)
    with pytest.raises(RunFileError, match=rf"{bad} is not a readable fishrl-eval result \({said}"):
        load_results([bad])


def test_a_figure_that_fails_to_write_leaves_the_last_good_one_and_no_partial_file(result, tmp_path, monkeypatch):
    out = tmp_path / "figs"
    make_figures([result], out)
    good = (out / "fig7_yaw_manoeuvre.png").read_bytes()

    def full_disk(self, f, **kwargs):
        f.write(b"\x89PNG partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full_disk)
    with pytest.raises(OSError, match="no space left on the device for .*fig7_yaw_manoeuvre.png"):
        make_figures([result], out)
    assert (out / "fig7_yaw_manoeuvre.png").read_bytes() == good
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]


def test_two_results_with_one_label_are_refused_naming_both_never_merged(result, tmp_path):
    """policy=<run> and policy=<run>/checkpoints/policy_best.pt get one default label: both folders
    and the checkpoint each evaluated are named, and nothing is drawn."""
    meta = json.loads((result / "eval_meta.json").read_text())
    assert "checkpoint" in meta  # which file was evaluated (None for the baseline)
    other = _copy(result, tmp_path / "other")
    (other / "eval_meta.json").write_text(json.dumps({**meta, "checkpoint": "run/checkpoints/policy_best.pt"}))
    with pytest.raises(RunFileError, match=rf"two yaw_manoeuvre results are labelled 'baseline': {result} .*{other}"):
        make_figures([result, other], tmp_path / "figs")
    assert not (tmp_path / "figs").exists()


def test_figures_into_a_named_folder_leave_no_log_folder_and_no_log_among_them(result, tmp_path):
    """fishrl-figures out=<folder>: the figures there, no figures.log beside them, and no dated
    outputs/figures/<time>/ folder holding a log of its own."""
    import sys

    out = tmp_path / "figs"
    cmd = [str(Path(sys.executable).parent / "fishrl-figures"), f"results=[{result}]", f"out={out}"]
    done = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (out / "fig7_yaw_manoeuvre.png").exists() and not list(out.rglob("*.log"))
    assert not (out / ".hydra").exists()  # Hydra's record of the command stays out of the figures
    assert not (tmp_path / "outputs").exists()


def test_validation_curves_pool_the_seeds_of_a_configuration_and_never_two_configurations(tmp_path, monkeypatch):
    """validation_vs_wall_time.png: one line per configuration (the card's label without its seed),
    so two different runs of one algorithm are two lines, not a "mean of 2"."""
    import pandas as pd

    import fishrl.figures as figures

    card = {"obs": "state", "reward": "hold", "terminate_on_target": False, "algorithm": "ddpg"}
    runs = []
    for experiment, seed in (("hold", 0), ("hold", 1), ("agent", 0)):
        d = tmp_path / f"{experiment}_{seed}"
        d.mkdir()
        (d / "card.json").write_text(json.dumps({**card, "experiment": experiment, "seed": seed}))
        rows = {"eval/mean_abs_error_deg": [9.0, 5.0], "time/collect": [1.0, 2.0], "time/update": [1.0, 2.0]}
        pd.DataFrame({**rows, "time/eval": [0.1, 0.2]}).to_csv(d / "metrics.csv", index=False)
        runs.append(d)
    drawn = {}
    monkeypatch.setattr(figures, "_save", lambda fig, out, name: drawn.setdefault(name, fig) and [])
    figures.fig_validation_curves(runs, tmp_path)
    labels = [t.get_text() for t in drawn["validation_vs_wall_time"].axes[0].get_legend().get_texts()]
    assert labels == ["hold_hold_hold (best so far; mean of 2 seeds, band min-max)", "agent_hold_hold"]


def test_fig8_marks_each_configurations_unsettled_targets_in_its_own_colour(tmp_path, monkeypatch):
    """Every configuration's "not settled" was the same red x at one height: two configurations'
    marks could not be told apart, and one hid the other."""
    import pandas as pd

    import fishrl.figures as figures

    def table(unsettled: list[float]) -> pd.DataFrame:
        targets = np.arange(-170.0, 190.0, 10.0)
        times = [np.nan if t in unsettled else 3.0 for t in targets]
        return pd.DataFrame({"target_deg": targets, "settling_time_s": times})

    results = {"a_seed0": {"table": table([90.0])}, "b_seed0": {"table": table([90.0, 100.0])}}
    drawn = {}
    monkeypatch.setattr(figures, "_save", lambda fig, out, name: drawn.setdefault(name, fig) and [])
    figures.fig8(results, tmp_path)
    lines = {ln.get_label(): ln for ln in drawn["fig8_settling_time"].axes[0].get_lines()}
    a, b = lines["a: not settled"], lines["b: not settled"]
    assert a.get_color() == lines["a"].get_color() != b.get_color() == lines["b"].get_color()
    assert a.get_ydata()[0] != b.get_ydata()[0]  # at 90 deg both: one above the other


# ------------------------------------------------------------------ fishrl-figures with nothing to draw
def test_fishrl_figures_with_nothing_to_draw_exits_2_and_has_its_own_help(monkeypatch, capsys):
    from fishrl.cli import figures

    for argv in ([], ["out=somewhere"]):
        monkeypatch.setattr(sys, "argv", ["fishrl-figures", *argv])
        with pytest.raises(SystemExit) as info:
            figures()
        assert info.value.code == 2 and "nothing to draw" in capsys.readouterr().err
    monkeypatch.setattr(sys, "argv", ["fishrl-figures", "--help"])
    with pytest.raises(SystemExit) as info:
        figures()
    page = capsys.readouterr().out
    assert (
        info.value.code == 0
        and "results" in page
        and "never docs/" not in page
        and "default: this command's own" in page
    )


def test_fishrl_figures_default_output_is_not_the_committed_docs_folder():
    from omegaconf import OmegaConf

    assert OmegaConf.load(Path(__file__).resolve().parents[1] / "conf" / "figures.yaml").out is None
