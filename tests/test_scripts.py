"""The scripts in sweeps/ and tools/: a bad argument is a usage error (exit 2) naming it, not a traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    "script, args, said",
    [
        ("sweeps/run_label.py", [], "the following arguments are required: run_dir"),
        ("sweeps/gait_front.py", ["--gaits", "-5"], "--gaits -5: give a number of gaits >= 1"),
        ("tools/cfg_flow.py", ["experiment=nonexistent"], "there is no conf/experiment/nonexistent.yaml"),
    ],
    ids=["run_label_no_args", "gait_front_negative", "cfg_flow_unknown_preset"],
)
def test_a_bad_argument_is_a_usage_error_not_a_traceback(script, args, said):
    result = subprocess.run([sys.executable, str(ROOT / script), *args], capture_output=True, text=True, timeout=300)
    assert result.returncode == 2 and said in result.stderr and "Traceback" not in result.stderr, result.stderr


def test_run_label_names_a_run_without_a_card_instead_of_a_traceback(tmp_path):
    (tmp_path / "status.json").write_text('{"status": "complete"}')
    script = [sys.executable, str(ROOT / "sweeps" / "run_label.py"), str(tmp_path)]
    result = subprocess.run(script, capture_output=True, text=True, timeout=300)
    assert result.returncode == 2 and "card.json" in result.stderr and "Traceback" not in result.stderr
