"""How this tool names and writes files: a name from a command line or a result file is one plain
file or folder name, and a file is replaced whole or not at all (a temporary file beside it, then
a rename), readable by the folder's other users as `open()` would make it; JSON that every
reader parses; where a write would land and how much room it has."""

from __future__ import annotations

import errno
import json
import math
import os
import re
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any


def path_safe(name: object, default: str = "fishrl") -> str:
    """`name` as one plain file or folder name: anything but letters, digits and `_.+-` (path
    separators among them) becomes `_`, and leading dots go (`../../X` -> `_.._X`); empty: `default`.
    The run folder (`outputs/train/${path_safe:${name}}/...`), the trackers' experiment and the
    figures' tables are named through it."""
    cleaned = re.sub(r"[^A-Za-z0-9_.+-]", "_", str(name)).lstrip(".")
    return cleaned or default


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], object]) -> Path:
    """Replace `path` with what `write(f)` writes to a binary file: whole, or (on any error) not
    at all, the old file intact. A full disk says so, naming the file. The mode is what the umask
    gives a new file (mkstemp's 0600 would hide a run's log from the others sharing its folder)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:  # through a Python file, a full disk is OSError(ENOSPC)
            write(f)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except OSError as err:
        if err.errno != errno.ENOSPC:
            raise
        raise OSError(errno.ENOSPC, f"no space left on the device for {path} (the file it replaces is intact)") from err
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    """`text` (UTF-8) to `path`, by `atomic_write`."""
    return atomic_write(path, lambda f: f.write(text.encode()))


def to_json(obj: Any, **kwargs) -> str:
    """JSON that every reader parses: NaN and infinities (Python's json writes bare `NaN`, which is
    not JSON) become null; anything else that json cannot write becomes its float, or its string."""

    def clean(x):
        if isinstance(x, dict):
            return {str(k): clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, bool) or x is None or isinstance(x, (int, str)):
            return x
        try:
            x = float(x)
        except (TypeError, ValueError):
            return str(x)
        return x if math.isfinite(x) else None

    return json.dumps(clean(obj), allow_nan=False, **kwargs)


def existing_folder(path: Path) -> Path | None:
    """The nearest of `path` and its parents that exists (where a write under `path` lands)."""
    path = Path(path)
    return next((p for p in (path, *path.parents) if p.exists()), None)


def free_bytes(path: Path) -> tuple[Path, int]:
    """(the folder that holds `path`, the bytes free on its disk), for a size check before a write."""
    folder = existing_folder(path) or Path("/")  # a relative path's parents end at "."; "/" always exists
    return folder, shutil.disk_usage(folder).free
