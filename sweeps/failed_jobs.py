"""The failed jobs under a sweep folder: `python sweeps/failed_jobs.py ROOT` prints `  <job>: <error>`
for each job whose status.json says failed (at any depth) and exits 1 if there is one, else 0.

Why: a failed job inside a multirun does not make fishrl-eval exit non-zero (the sweep goes on), so
the scripts that draw figures from a sweep (figures.sh, reproduce.sh) look here first. status.json,
not error.txt: a job rerun after a failure keeps its old error.txt but says complete."""

from __future__ import annotations

import json
import sys
from pathlib import Path


def failed_jobs(root: Path) -> list[tuple[Path, str]]:
    out = []
    for status in sorted(root.rglob("status.json")):
        try:
            record = json.loads(status.read_text())
        except (OSError, ValueError) as err:  # a torn status is a job that did not finish cleanly
            out.append((status.parent, f"unreadable status.json ({err})"))
            continue
        if isinstance(record, dict) and record.get("status") == "failed":
            out.append((status.parent, str(record.get("error", "see its error.txt"))))
    return out


if __name__ == "__main__":
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_dir():
        sys.exit(f"usage: python {sys.argv[0]} SWEEP_DIR (a folder; got {sys.argv[1:]})")
    failed = failed_jobs(Path(sys.argv[1]))
    for job, error in failed:
        print(f"  {job}: {error}")
    sys.exit(1 if failed else 0)
