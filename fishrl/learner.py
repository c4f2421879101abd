"""What a learner is to the one training loop (`fishrl.train`): a way of turning the env's
experience into a policy, plugged into the loop that owns the run's life (its files, log,
validation, kept policies, checkpoints and card).

A learner names the fields of the config it reads (`reads`: its groups, `cfg.agent`, and plain
values such as `seed`); the loop builds the training env and hands the learner that env, the run
folder and those fields, never the whole config. From them it builds its actor and (if it has one)
replay buffer, does one unit of work per step of `steps()` (a collected batch and its updates; a
DAgger round), says when the run is done and which hooks are due, and hands the checkpoint what it
must restore (`state_dict` / `load_state_dict`). It is registered where it is defined
(`@LEARNERS.add("name")`); the loop (`fishrl.train.make_learner`) imports `PLUG_INS` and picks one
by `learner_name`. A new algorithm is one module with one such class.
"""

from __future__ import annotations

import abc
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar

from fishrl.config import DistillConfig
from fishrl.registry import Registry
from fishrl.run.state import TrainState

LEARNERS: Registry[type[Learner]] = Registry("learner", "distill.teacher picks distill, else rl", stamp="name")
PLUG_INS = ("fishrl.rl", "fishrl.distill")  # the modules that define the shipped learners


def learner_name(distill: DistillConfig) -> str:
    """`distill` with a teacher to learn from (`distill.teacher`), else `rl` (`agent.algorithm`)."""
    return "distill" if distill.teacher is not None else "rl"


class Learner(abc.ABC):
    """One learning algorithm behind the loop. Attributes the loop reads: `env` (its RNG is
    checkpointed), `actor` and `spec` (what validation swims and the kept policies save), `buffer`
    (a replay buffer checkpointed in its own file, or None), `device`, and `unit` / `total`
    (the progress bar's)."""

    name: ClassVar[str]
    reads: ClassVar[tuple[str, ...]]  # the config's fields the loop hands `__init__` by name
    unit: ClassVar[str] = "frames"
    env: Any
    actor: Any
    spec: Any
    buffer: Any = None
    keys: list = []  # what a transition in `buffer` holds (a memmap buffer's size on disk)
    device: str = "cpu"
    total: int

    @abc.abstractmethod
    def __init__(self, env, run_dir: Path, **fields: Any) -> None:
        """Build the actor and the learner's data for `env` (seeded) from the config's `fields`
        (those `reads` names; a memmap buffer under `run_dir`)."""

    @abc.abstractmethod
    def steps(self, state: TrainState, stop) -> Iterator[bool]:
        """Do the work one step at a time (counters, `state.pending` updated in place); yield after
        each, True when the step is whole (a validation and a log row may follow it), False when a
        stop cut it short (only a checkpoint follows)."""

    @abc.abstractmethod
    def done(self, counters: dict) -> bool:
        """Whether the run has done all it was asked to."""

    def progress(self, counters: dict) -> int:
        """Where the progress bar stands (in `unit`)."""
        return counters["frames"]

    def start(self, state: TrainState) -> None:  # noqa: B027 - a hook most learners need not fill
        """Called once after the restore, before the first step."""

    def validation_due(self, state: TrainState, done: bool, interval: int) -> bool:
        """Every `interval` frames (`validation.interval_frames`; 0: never), and the last policy too
        (policy_best is chosen among all)."""
        frames, last = state.counters["frames"], state.last["val"]
        due = frames - last >= interval or (done and last < frames)
        return bool(interval and state.counters["updates"] and due)

    def log_due(self, state: TrainState, finished: bool, interval: int) -> bool:
        """Every `interval` frames (`logger.interval_frames`) and at the end."""
        return state.counters["frames"] - state.last["log"] >= interval or finished

    def checkpoint_due(self, state: TrainState, interval: int) -> bool:
        """Every `interval` frames (`checkpoint.interval_frames`; a stop and the end checkpoint anyway)."""
        return state.counters["frames"] - state.last["ckpt"] >= interval

    def rows(self) -> int:
        """What the learner's data holds (card.json's `buffer_rows_at_start`)."""
        return len(self.buffer) if self.buffer is not None else 0

    def summary(self, counters: dict) -> dict[str, Any]:
        """The counters final_metrics.json and the card report."""
        return {k: counters[k] for k in ("frames", "updates", "episodes")}

    @abc.abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """What a checkpoint holds of the learner (tensors and plain data), beside the loop's state,
        the RNGs and the buffer's file."""

    @abc.abstractmethod
    def load_state_dict(self, state: dict[str, Any]) -> None: ...

    def state_bytes(self) -> int:
        """About how many bytes `state_dict()` takes on disk (checked free before a checkpoint)."""
        return 64 << 20

    def close(self) -> None:  # noqa: B027 - a hook most learners need not fill
        """Stop what the learner started (a collector's workers)."""
