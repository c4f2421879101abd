"""Rewrite shipped runs in today's policy format and preset names, once, and keep one policy per run.

    python tools/upgrade_runs.py docs/runs              # every run under it, in place
    python tools/upgrade_runs.py docs/runs --check      # exit 1 if any file is in an earlier format

An earlier fishrl wrote `fishrl-policy-v1`, whose spec could lack keys that were added later: the
actor's output layer (`head`, before SAC: always the deterministic one), how a pixel policy's images
were drawn (`render`, before it was recorded: every such run drew them with the defaults, which
evaluation then used, so they are written here) and the commanded speeds (`speed_command`, before
they existed: none). Today's `fishrl-policy-v2` requires every key, and loading a v1 file is refused
with this command. The weights and the meta are copied as they are, so every evaluation of an
upgraded policy is what it was.

A run folder that holds both `checkpoints/policy.pt` (its last actor) and `policy_best.pt` (the
validated one, which the figures draw and `policy=<run folder>` means) keeps the kept one only.

Presets that were renamed (`RENAMED`) are written under today's names in each run's command
(`command.txt`) and overrides (`card.json`, `status.json`), so that the command a run shipped
with runs again as it is. The card's `experiment` (the preset it was trained under, which
`label=card` labels it by) stays, so that no figure's label changes.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import torch

from fishrl.agents.checkpoint import POLICY_FORMAT, atomic_save
from fishrl.agents.networks import PolicySpec, render_settings
from fishrl.config import ObsConfig
from fishrl.run.files import atomic_write_text, to_json

V1 = "fishrl-policy-v1"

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
"""The studies' presets that moved from conf/experiment/ into conf/experiment/ablations/."""

RENAMED = {
    "yaw_hold_l1_stronger": "hold",
    "yaw_hold_pixels": "hold_pixels",
    "yaw_hold_pixels_fast": "ablations/hold_pixels_fast",
    "paper_yaw": "paper",
    **{name: f"ablations/{name}" for name in ABLATIONS},
}
"""An earlier preset name -> the preset it is now (the same config)."""

_EXPERIMENT = re.compile(r"(?<![\w.])((?:\+|~|\+\+)?experiment=)([\w/,]+)")


def renamed(text: str) -> str:
    """`text` with every `experiment=<name>` (a comma sweep too) under today's preset names."""

    def sub(m: re.Match) -> str:
        return m[1] + ",".join(RENAMED.get(n, n) for n in m[2].split(","))

    return _EXPERIMENT.sub(sub, text)


def upgrade_names(folder: Path, check: bool = False) -> list[Path]:
    """The command.txt, card.json and status.json files under `folder` that name a renamed preset,
    rewritten under today's names (with `check`, only listed)."""
    changed = []
    for path in sorted(p for p in folder.rglob("*") if p.name in ("command.txt", "card.json", "status.json")):
        text = path.read_text()
        if path.suffix == ".json":
            record = json.loads(text)
            if not isinstance(record, dict) or not isinstance(record.get("overrides"), list):
                continue
            new_overrides = [renamed(o) for o in record["overrides"]]
            if new_overrides == record["overrides"]:
                continue
            new = to_json({**record, "overrides": new_overrides}, indent=2) + ("\n" if text.endswith("\n") else "")
        else:
            new = renamed(text)
            if new == text:
                continue
        changed.append(path)
        if not check:
            atomic_write_text(path, new)
    return changed


def upgraded_spec(spec: dict) -> dict:
    """A v1 spec with every key of today's, filled as the earlier fishrl read it."""
    out = {"head": "deterministic", "render": None, "speed_command": None, **spec}
    if out["image_size"] is not None and out["render"] is None:
        out["render"] = render_settings(ObsConfig(mode="pixels", size=out["image_size"]))
    PolicySpec.from_dict(out)  # it must build (a ValueError names the key)
    return out


def upgrade(folder: Path, check: bool = False) -> tuple[list[Path], list[Path]]:
    """(the policies rewritten, the duplicate last policies removed); with `check`, only listed."""
    rewritten, removed = [], []
    for path in sorted(folder.rglob("*.pt")):
        data = torch.load(path, map_location="cpu", weights_only=True)
        if not isinstance(data, dict) or data.get("format") != V1:
            continue
        rewritten.append(path)
        if not check:
            atomic_save({**data, "format": POLICY_FORMAT, "spec": upgraded_spec(dict(data["spec"]))}, path)
    for last in sorted(folder.rglob("checkpoints/policy.pt")):
        if (last.parent / "policy_best.pt").is_file():
            removed.append(last)
            if not check:
                last.unlink()
    return rewritten, removed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", type=Path, help="a folder of runs (docs/runs) or one run")
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 if anything would change")
    args = parser.parse_args()
    rewritten, removed = upgrade(args.folder, args.check)
    names = upgrade_names(args.folder, args.check)
    verbs = ("to rewrite", "to remove") if args.check else ("rewritten", "removed")
    print(f"{len(rewritten)} policies {verbs[0]} ({V1} -> {POLICY_FORMAT}); ", end="")
    print(f"{len(removed)} duplicate policy.pt {verbs[1]}; ", end="")
    print(f"{len(names)} commands and cards {verbs[0]} with today's preset names")
    if args.check and (rewritten or removed or names):
        sys.exit(1)


if __name__ == "__main__":
    main()
