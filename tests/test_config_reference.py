"""tools/config_reference.py: docs/reference/config.md covers every field, described, and is current."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

from conftest import load_tool

ROOT = Path(__file__).resolve().parents[1]


def test_the_config_reference_is_current_and_every_field_is_described():
    """A field added without a docstring, or a docstring changed without regenerating the page,
    fails here, naming the field or the page."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "config_reference.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-3000:]


@dataclasses.dataclass
class _Inner:
    width: int = 3
    """How wide."""
    bare: float = 1.0


@dataclasses.dataclass
class _Outer:
    inner: _Inner = dataclasses.field(default_factory=_Inner)
    rate: float = 0.5
    """How fast (1/s)."""


def test_the_reference_reads_each_fields_docstring_under_its_dotted_path():
    tool = load_tool("config_reference")
    found = {path: doc for path, _, doc in tool.leaves(_Outer, "group.")}
    assert found == {"group.inner.width": "How wide.", "group.inner.bare": "", "group.rate": "How fast (1/s)."}
