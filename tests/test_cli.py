"""fishrl.cli: the commands' own flags, answered before any config is composed."""

from __future__ import annotations

import importlib.metadata
import sys
from pathlib import Path

import forkcli
import pytest

import fishrl

BIN = Path(sys.executable).parent


@pytest.mark.parametrize("command", ["train", "eval", "simulate", "figures", "report"])
def test_every_command_prints_the_packages_version(command, tmp_path):
    done = forkcli.run([str(BIN / f"fishrl-{command}"), "--version"], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == f"fishrl-{command} (fishrl) {fishrl.__version__}"
    assert fishrl.__version__ == importlib.metadata.version("fishrl")  # one version: the package's metadata
    assert list(tmp_path.iterdir()) == []  # no run folder
