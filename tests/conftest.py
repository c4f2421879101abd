"""Shared test set-up: one torch thread (fast on small CPUs), the tests folder on sys.path, the
one way tests compose a command's config (`compose_config`, also the `compose` fixture), and a
short training subprocess to kill, stop and resume (`debug_train_cmd`, `checkpoint_frames`), and
the one way a test waits for a process to reach a point (`wait_for`)."""

import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

sys.path.insert(0, str(Path(__file__).parent))
torch.set_num_threads(1)

CONF = Path(__file__).resolve().parents[1] / "conf"
BIN = Path(sys.executable).parent  # the venv's console scripts (fishrl-train, ...)


def load_tool(name: str):
    """tools/<name>.py imported as a module (the tools are scripts, not a package), registered in
    `sys.modules` under its name so that its dataclasses can look their module up."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, CONF.parent / "tools" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def compose_config(name: str, *overrides: str):
    """conf/<name>.yaml composed with `overrides`: a DictConfig, as Hydra hands it to the job."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return hydra_compose(name, overrides=list(overrides))


def pytest_collection_modifyitems(config, items):
    """The cluster tests first (`cluster` marker, the time-limit one leading), so that with one
    pytest-xdist worker per core their waits on SLURM and Ray overlap the rest of the suite
    instead of ending it; otherwise the collection's order."""

    def rank(item):
        if item.get_closest_marker("cluster") is None:
            return 2
        return 0 if "time_limit" in item.name else 1

    items.sort(key=rank)  # stable: the order within each rank is the collection's


@pytest.fixture
def compose():
    """`compose("train", "experiment=debug", ...)`: `compose_config` as a fixture."""
    return compose_config


def debug_train_cmd(
    run_dir: Path, *extra: str, obs: str = "state", frames: int = 320, checkpoint_every: int = 16, log_every: int = 8
) -> list[str]:
    """`fishrl-train experiment=debug` into `run_dir` as a subprocess: a few hundred frames,
    checkpointed and logged often, so a test can kill, stop and resume it."""
    return [
        str(BIN / "fishrl-train"),
        "experiment=debug",
        f"obs={obs}",
        f"collector.total_frames={frames}",
        f"checkpoint.interval_frames={checkpoint_every}",
        f"logger.interval_frames={log_every}",
        "progress_bar=false",
        f"hydra.run.dir={run_dir}",
        *extra,
    ]


def checkpoint_frames(run_dir: Path) -> int:
    """The frames of `run_dir`'s latest training state (0 while it is absent or mid-write)."""
    try:
        return int(torch.load(run_dir / "checkpoints" / "training_state.pt", weights_only=True)["counters"]["frames"])
    except Exception:  # noqa: BLE001 - mid-write or absent
        return 0


def wait_for(
    ready, *, proc: subprocess.Popen | None = None, timeout: float = 900.0, every: float = 0.05, what: str | None = None
):
    """Poll `ready()` until it returns something true, and return that. Fails when `timeout` s pass
    first or, given `proc`, when that process ends first: the run it watches was too short to catch
    in the act, so the test would otherwise check nothing. `what` (else `ready`'s docstring) names
    what it waits for in the failure."""
    what = what or ready.__doc__ or "the condition"
    deadline = time.monotonic() + timeout
    while True:
        found = ready()
        if proc is not None and proc.poll() is not None:  # ended, with or without reaching it
            raise AssertionError(f"the process ended (exit {proc.returncode}) before {what}; make its run longer")
        if found:
            return found
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(every)
