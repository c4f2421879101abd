"""Names that become file and folder names: a config's `name`, a policy's label. Whatever a
command line or a result file says, such a name cannot point outside the folder it is written in."""

from __future__ import annotations

import re


def path_safe(name: object, default: str = "fishrl") -> str:
    """`name` as one plain file or folder name: anything but letters, digits and `_.+-` (path
    separators among them) becomes `_`, and leading dots go (`../../X` -> `_.._X`); empty: `default`.
    The run folder (`outputs/train/${path_safe:${name}}/...`), the trackers' experiment and the
    figures' tables are named through it."""
    cleaned = re.sub(r"[^A-Za-z0-9_.+-]", "_", str(name)).lstrip(".")
    return cleaned or default
