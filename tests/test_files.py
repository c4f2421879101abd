"""fishrl.run.files: a name from a command line is one plain file or folder name."""

from __future__ import annotations

import sys
from pathlib import Path

import forkcli
import pytest

from fishrl.run.files import path_safe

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


def test_a_replaced_file_is_whole_or_the_old_one_and_readable_by_the_folders_users(tmp_path):
    import os

    from fishrl.run.files import atomic_write, atomic_write_text

    path = tmp_path / "metrics.csv"
    old = os.umask(0o022)
    try:
        atomic_write_text(path, "frames\n8\n")
    finally:
        os.umask(old)
    assert path.read_text() == "frames\n8\n" and path.stat().st_mode & 0o777 == 0o644  # not mkstemp's 0600

    def torn(f):
        f.write(b"frames\n8\n16")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match=r"no space left on the device for .*metrics.csv \(the file it replaces"):
        atomic_write(path, torn)
    assert path.read_text() == "frames\n8\n" and [p.name for p in tmp_path.iterdir()] == ["metrics.csv"]
