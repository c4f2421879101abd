"""Errors that name the problem and the fix."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from typing import Any


class ConfigError(ValueError):
    """A configuration value is wrong; the message says which key, the value, and what is allowed."""


class RunFileError(ValueError):
    """A file in a run folder is not what this tool wrote (crafted, torn, or a link out of the
    folder); the message names the file and what to do with it. Nothing is overwritten."""


class CheckpointError(RuntimeError):
    """A checkpoint is missing, corrupt, or from another model configuration."""


class PhysicsError(FloatingPointError):
    """The simulation produced a non-finite or exploding state. `trajectory`: what was simulated up
    to it (the simulator attaches it, so `fishrl-simulate` writes the rows before the fault)."""

    trajectory: Any = None


def unknown_key_message(group: str, key: str, valid: Iterable[str]) -> str:
    valid = sorted(valid)
    close = difflib.get_close_matches(key, valid, n=1, cutoff=0.5)
    hint = f" Did you mean '{close[0]}'?" if close else ""
    return (
        f"unknown key '{group}.{key}'.{hint} Valid keys of '{group}': {', '.join(valid)}. "
        f"Fix the spelling in conf/{group.split('.')[0]}/ or on the command line."
    )
