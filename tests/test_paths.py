"""fishrl.paths: a name from a command line is one plain file or folder name."""

from __future__ import annotations

import sys
from pathlib import Path

import forkcli
import pytest

from fishrl.paths import path_safe

BIN = Path(sys.executable).parent


@pytest.mark.parametrize(
    "name, safe",
    [("hold_pixels", "hold_pixels"), ("../../X", "_.._X"), ("/etc/x", "_etc_x"), ("..", "fishrl"), ("a b", "a_b")],
)
def test_path_safe_keeps_plain_names_and_flattens_paths(name, safe):
    assert path_safe(name) == safe and "/" not in path_safe(name)


@pytest.mark.slow
def test_fishrl_train_puts_the_run_folder_under_outputs_train_whatever_the_name(tmp_path):
    cwd = tmp_path / "a" / "b" / "c"
    cwd.mkdir(parents=True)
    cmd = [str(BIN / "fishrl-train"), "experiment=debug", "obs=state", "collector.total_frames=16"]
    result = forkcli.run([*cmd, "name=../../../X"], cwd=cwd, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-2000:]
    (folder,) = (cwd / "outputs" / "train").iterdir()
    assert folder.name == "_.._.._X" and list(folder.glob("*/card.json"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a"]  # nothing beside the working folder
