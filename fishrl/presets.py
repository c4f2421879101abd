"""Preset names that changed: `experiment=<old>` on any command line still
works, is rewritten to the new name with a note, and composes the same config (the shipped cards
and `docs/` name runs by the old ones). Pure Python: the command front reads it before Hydra."""

from __future__ import annotations

from collections.abc import Sequence

ABLATIONS = (
    "yaw_hold",
    "yaw_hold_l1",
    "yaw_hold_l1_strong",
    "yaw_hold_l1_strongest",
    "yaw_hold_lr_anneal",
    "yaw_hold_quiet",
    "yaw_hold_short_horizon",
    "yaw_hold_slow_actor",
    "fast_yaw_hold",
    "hold_pixels_fast",
)
"""The studies' presets that moved from conf/experiment/ into conf/experiment/ablations/ (the
presets of the studies in docs/reproduction.md, not for a first run; hold_pixels_fast on 2026-12-18,
when hold_pixels_distilled replaced it as the fast pixel route)."""

NEW_ABLATIONS = (
    "agent_commanded",
    "agent_commanded_brisk",
    "agent_commanded_cruise",
    "agent_commanded_cruise_pixels_fast",
    "agent_commanded_distilled",
    "agent_commanded_distilled_pixels_fast",
    "agent_commanded_pixels_fast",
    "hold_pixels_fast_wide",
    "hold_pixels_1m",
)
"""Studies added to conf/experiment/ablations/ since: they never had a name at the top level."""

RENAMED = {
    "yaw_hold_l1_stronger": "hold",
    "yaw_hold_pixels": "hold_pixels",
    "yaw_hold_pixels_fast": "ablations/hold_pixels_fast",
    "paper_yaw": "paper",
    **{name: f"ablations/{name}" for name in ABLATIONS},
}
"""old experiment name -> its preset now."""


def current_name(name: str) -> str:
    """The preset an experiment name means today (a name that never changed: itself)."""
    return RENAMED.get(name, name)


def rename_presets(args: Sequence[str]) -> tuple[list[str], list[str]]:
    """`args` with every `experiment=<old>` (a comma sweep too) under its new name, and one note
    per renamed preset for the user."""
    out, notes = [], []
    for arg in args:
        key, sep, value = arg.partition("=")
        if sep and key.lstrip("+~") == "experiment" and value:
            names = value.split(",")
            new = [current_name(n) for n in names]
            notes += [
                f"experiment={o} is now experiment={n} (renamed; the same config)" for o, n in zip(names, new) if o != n
            ]
            arg = f"{key}={','.join(new)}"
        out.append(arg)
    return out, notes
