"""fishrl-report: a sweep folder -> one row a job, the seeds of a configuration pooled."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import forkcli
import pandas as pd
import pytest

from fishrl.report import aggregate, collect, compact

BIN = Path(sys.executable).parent


def _report(sweep: Path, *args: str):
    return forkcli.run(
        [str(BIN / "fishrl-report"), str(sweep), *args], cwd=sweep, capture_output=True, text=True, timeout=600
    )


def _job(sweep: Path, name: str, overrides: list[str], final: dict, status: str = "complete") -> None:
    (sweep / name / ".hydra").mkdir(parents=True)
    (sweep / name / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in overrides))
    (sweep / name / "status.json").write_text(json.dumps({"status": status}))
    (sweep / name / "final_metrics.json").write_text(json.dumps(final))


@pytest.mark.slow
def test_the_report_pools_seeds_and_refuses_an_unknown_metric(tmp_path):
    (tmp_path / "job0" / ".hydra").mkdir(parents=True)
    (tmp_path / "job0" / ".hydra" / "overrides.yaml").write_text("- seed=0\n")
    (tmp_path / "job0" / "status.json").write_text('{"status": "complete"}')
    (tmp_path / "job0" / "final_metrics.json").write_text(
        '{"frames": 10, "train/episode_reward": -1.5, "validation_best": {"mean_abs_error_deg": 9.5, "frames": 8}}'
    )
    (tmp_path / "job1" / ".hydra").mkdir(parents=True)
    (tmp_path / "job1" / ".hydra" / "overrides.yaml").write_text("- seed=1\n")
    (tmp_path / "job1" / "status.json").write_text('{"status": "complete"}')
    (tmp_path / "job1" / "final_metrics.json").write_text(
        '{"frames": 10, "train/episode_reward": -2.5, "validation_best": {"mean_abs_error_deg": 11.5, "frames": 8}}'
    )
    out = _report(tmp_path)
    assert out.returncode == 0, out.stderr
    assert "2 jobs: 2 complete, 0 failed" in out.stdout
    header, row = out.stdout.splitlines()[:2]  # compact: configuration, n, the validation's numbers over seeds
    assert header.split()[:2] == ["configuration", "n"] and "job0" not in out.stdout
    assert row.split()[1:] == ["2", "10.5", "+-", "1.4"], row  # mean and std of 9.5 and 11.5
    wide = _report(tmp_path, "--wide")
    assert "job0" in wide.stdout and "train/episode_reward:mean" in wide.stdout
    summary = pd.read_csv(tmp_path / "report.csv")
    assert math.isclose(summary["train/episode_reward:mean"].iloc[0], -2.0)
    assert math.isclose(summary["validation_best/mean_abs_error_deg:mean"].iloc[0], 10.5)  # nested dicts flattened
    # a metric the sweep lacks: exit 2 naming the ones it has, and nothing (report.png) rewritten
    before = {p.name: p.stat().st_mtime_ns for p in tmp_path.glob("report*")}
    bad = _report(tmp_path, "--metric", "nosuch")
    assert bad.returncode == 2 and "--metric 'nosuch' is none of the sweep's metrics: frames," in bad.stderr
    assert {p.name: p.stat().st_mtime_ns for p in tmp_path.glob("report*")} == before


def test_the_compact_table_names_each_setting_and_the_time_to_target_over_seeds(tmp_path):
    """A configuration reads key=value; the frames and seconds to target pool the seeds that met
    the targets and say how many did ("- (0/n)" where none did)."""
    for seed, reached in enumerate([{"frames": 40000, "wall_s": 30.0}, {"frames": 60000, "wall_s": 50.0}, None]):
        final = {"frames": 100000, **({"time_to_target": reached} if reached else {})}
        _job(tmp_path, f"fast{seed}", ["agent.utd_ratio=2", f"seed={seed}"], final)
        _job(tmp_path, f"slow{seed}", ["agent.utd_ratio=1", f"seed={seed}"], {"frames": 100000})
    table = compact(aggregate(collect(tmp_path))).set_index("configuration")
    assert table.loc["agent.utd_ratio=2", "s to target"] == "40 +- 14 (2/3)"
    assert table.loc["agent.utd_ratio=2", "frames to target"] == "50000 +- 14142 (2/3)"
    assert table.loc["agent.utd_ratio=1", "s to target"] == "- (0/3)"


def test_one_bad_job_marks_its_report_row_and_the_report_goes_on(tmp_path):
    """A torn eval_meta.json, an empty result CSV or a torn overrides.yaml in one job aborted the
    whole fishrl-report; a folder with no jobs was a raw FileNotFoundError."""
    from fishrl.report import collect

    for n, damage in enumerate(["good", "torn_meta", "empty_csv", "torn_overrides"]):
        job = tmp_path / f"{n}_{damage}"
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(
            "- [unclosed\n" if damage == "torn_overrides" else f"- seed={n}\n"
        )
        (job / "status.json").write_text('{"status": "complete"}')
        (job / "eval_meta.json").write_text(
            '{"suite": "yaw_' if damage == "torn_meta" else '{"suite": "yaw_manoeuvre"}'
        )
        (job / "yaw_manoeuvre.csv").write_text("" if damage == "empty_csv" else "settling_time_s\n12.5\n")
    jobs = collect(tmp_path).set_index("job")
    assert jobs.loc["0_good", "eval/settling_time_s"] == 12.5 and jobs.loc["0_good", "error"] == ""
    assert "unreadable evaluation result (JSONDecodeError" in jobs.loc["1_torn_meta", "error"]
    assert "unreadable evaluation result (EmptyDataError" in jobs.loc["2_empty_csv", "error"]
    assert "unreadable .hydra/overrides.yaml" in jobs.loc["3_torn_overrides", "error"]
    empty = tmp_path / "empty"
    empty.mkdir()
    out = _report(empty)
    assert out.returncode == 2 and "holds no Hydra job folders" in out.stderr and "Traceback" not in out.stderr


# ------------------------------------------------------------------ status files and the report
def test_a_crafted_status_file_reads_as_no_status_and_a_torn_final_metrics_marks_its_report_row(tmp_path):
    from fishrl.report import collect
    from fishrl.run.folder import read_status

    for n, final in enumerate(['{"frames": 32, "train/updates": 24}', '{"frames": 3']):
        job = tmp_path / str(n)
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- seed={n}\n")
        (job / "status.json").write_text("[1, 2]" if n else '{"status": "complete"}')
        (job / "final_metrics.json").write_text(final)
    assert read_status(tmp_path / "1") == {}
    jobs = collect(tmp_path).set_index("job")
    assert jobs.loc["0", "frames"] == 32 and jobs.loc["0", "error"] == ""
    assert jobs.loc["1", "status"] == "unknown" and "unreadable final_metrics.json" in jobs.loc["1", "error"]
