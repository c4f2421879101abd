"""The training loop's own state between checkpoints: counters, the best validation, the statistics
of the next log row, the hook clocks, the update debt, the wall time so far and a record of each
sitting (card.json's `sittings`: how a run that spanned several processes was run)."""

from __future__ import annotations

import dataclasses
import time


@dataclasses.dataclass
class TrainState:
    """The training loop's own state, what a checkpoint holds of it besides the networks, optimizers,
    RNGs and buffer: the counters, the best validation (policy_best.pt's), the statistics gathered
    for the next log row, the frame each hook last ran at, the timers, the fractional update debt,
    the wall time of the sittings before this one (a resumed run's card counts them all), a
    record of each sitting (`start_sitting`), which card.json ships as `sittings`, and the frames
    and wall seconds at which a validation first met the targets (`met_targets`; card.json's
    `time_to_target`)."""

    counters: dict[str, int] = dataclasses.field(
        default_factory=lambda: dict.fromkeys(("frames", "updates", "episodes", "iteration"), 0)
    )
    best: dict[str, float] = dataclasses.field(default_factory=dict)
    pending: dict[str, list[float]] = dataclasses.field(default_factory=dict)
    last: dict[str, int] = dataclasses.field(default_factory=dict)
    timers: dict[str, float] = dataclasses.field(
        default_factory=lambda: dict.fromkeys(("collect", "update", "eval"), 0.0)
    )
    update_debt: float = 0.0
    wall_s: float = 0.0
    sittings: list[dict] = dataclasses.field(default_factory=list)
    first_met: dict[str, float] = dataclasses.field(default_factory=dict)

    @classmethod
    def resumed(cls, counters: dict, best: dict, loop: dict) -> TrainState:
        """The state a checkpoint's counters, best and loop bookkeeping describe; from nothing, a
        fresh one. The log and validation clocks go on from the checkpoint; the checkpoint's starts
        at its frames."""
        start = counters["frames"]
        fresh = cls()
        return cls(
            counters=dict(counters),
            best=dict(best),
            pending={k: list(v) for k, v in loop.get("pending", {}).items()},
            last={**dict.fromkeys(("log", "val"), start), **loop.get("last", {}), "ckpt": start},
            timers=dict(loop.get("timers", fresh.timers)),
            update_debt=float(loop.get("update_debt", 0.0)),
            wall_s=float(loop.get("wall_s", 0.0)),
            sittings=plain_sittings(loop.get("sittings")),
            first_met=plain_first_met(loop.get("first_met")),
        )

    def loop(self, wall_s: float) -> dict:
        """The loop bookkeeping a checkpoint stores, with this sitting's record brought up to now
        (`end_sitting`), so a run killed after this checkpoint still says how far that sitting got."""
        keys = ("pending", "last", "timers", "update_debt", "first_met")
        return {**{k: getattr(self, k) for k in keys}, "wall_s": wall_s, "sittings": self.end_sitting(wall_s)}

    def met_targets(self, wall_s: float) -> None:
        """Note that this validation met the targets (`eval.metrics.targets_met`), if none did before."""
        if not self.first_met:
            self.first_met = {"frames": float(self.counters["frames"]), "wall_s": wall_s}

    def start_sitting(self, commit: str | None, buffer_rows: int, torch_threads: int, device: str) -> None:
        """Open this process's entry in `sittings`: when, from which commit, at how many frames, on
        which device (`config.device_name`), and what the replay buffer held then (0 after a resume
        that could not restore it)."""
        self.sittings.append(
            {
                "started": time.strftime("%Y-%m-%d %H:%M:%S"),
                "commit": commit,
                "frames_at_start": int(self.counters["frames"]),
                "buffer_rows_at_start": int(buffer_rows),
                "torch_threads": int(torch_threads),
                "device": device,
                "wall_s_before": self.wall_s,
            }
        )

    def end_sitting(self, wall_s: float) -> list[dict]:
        """`sittings` with this sitting's end (frames, time, its own wall seconds) brought up to now. The
        seconds are kept unrounded: a short sitting on a fast machine is still more than zero."""
        if self.sittings and "started" in self.sittings[-1]:
            now = self.sittings[-1]
            now.update(
                ended=time.strftime("%Y-%m-%d %H:%M:%S"),
                frames_at_end=int(self.counters["frames"]),
                wall_s=wall_s - now["wall_s_before"],
            )
        return self.sittings


def plain_sittings(saved) -> list[dict]:
    """A checkpoint's `sittings` as plain records (names to strings, numbers, None); anything else,
    as a crafted or torn file could hold, is dropped rather than shipped into a card."""
    plain = (str, int, float, type(None))
    if not isinstance(saved, list):
        return []
    return [
        dict(entry)
        for entry in saved
        if isinstance(entry, dict) and all(isinstance(k, str) and isinstance(v, plain) for k, v in entry.items())
    ]


def plain_first_met(saved) -> dict[str, float]:
    """A checkpoint's `first_met` as {frames, wall_s} numbers; anything else is dropped (not met)."""
    if not isinstance(saved, dict):
        return {}
    kept = {k: float(v) for k, v in saved.items() if k in ("frames", "wall_s") and isinstance(v, (int, float))}
    return kept if len(kept) == 2 else {}
