"""The release: the wheel `python -m build` makes, installed non-editable in a fresh venv outside the
repository, runs a training, an evaluation and the figures from an empty folder; one version."""

from __future__ import annotations

import re
import site
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import fishrl

ROOT = Path(__file__).resolve().parents[1]


def run(cmd: list[str], cwd: Path, timeout: int = 300) -> str:
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, f"{' '.join(cmd)}:\n{done.stdout[-2000:]}\n{done.stderr[-3000:]}"
    return done.stdout + done.stderr


def test_the_version_is_written_once_and_the_changelog_has_its_entry():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "version" not in project and "version" in project["dynamic"]  # read from fishrl.__version__
    assert re.fullmatch(r"\d+\.\d+\.\d+", fishrl.__version__)
    assert f"## [{fishrl.__version__}]" in (ROOT / "CHANGELOG.md").read_text()


@pytest.mark.slow
def test_the_wheel_installed_outside_the_repository_trains_evaluates_and_draws(tmp_path):
    """The console scripts of the built wheel, with the config tree it carries (no checkout beside
    it): `fishrl-train experiment=debug`, `fishrl-eval` of that run, `fishrl-figures` of that."""
    wheels = tmp_path / "wheels"
    run([sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", str(wheels), str(ROOT)], tmp_path)
    (wheel,) = wheels.glob("fishrl-*.whl")
    assert wheel.name.startswith(f"fishrl-{fishrl.__version__}-")
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", str(venv)], tmp_path)
    # the dependencies are this environment's (a plain path line: its editable fishrl is not loaded)
    (next(venv.glob("lib/python*/site-packages")) / "deps.pth").write_text(site.getsitepackages()[0] + "\n")
    run([str(venv / "bin/pip"), "install", "-q", "--no-deps", "--no-index", str(wheel)], tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    where = run([str(venv / "bin/python"), "-c", "import fishrl; print(fishrl.__file__)"], empty)
    assert str(venv) in where  # the installed copy, not the checkout
    assert fishrl.__version__ in run([str(venv / "bin/fishrl-train"), "--version"], empty)
    bin_dir = venv / "bin"
    run([str(bin_dir / "fishrl-train"), "experiment=debug", "progress_bar=false", "hydra.run.dir=run"], empty)
    assert (empty / "run/checkpoints/policy.pt").is_file() and (empty / "run/card.json").is_file()
    run([str(bin_dir / "fishrl-eval"), "policy=run", "eval=yaw_manoeuvre", "hydra.run.dir=ev"], empty)
    assert (empty / "ev/yaw_manoeuvre.csv").is_file()
    run([str(bin_dir / "fishrl-figures"), "results=[ev]", "out=figs"], empty)
    assert (empty / "figs/fig7_yaw_manoeuvre.png").stat().st_size > 10_000
