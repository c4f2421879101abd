"""Does a hold teacher leave its student room under the swing target? The share of a validation
grid's targets the teacher swings past 10 deg after settling, against a ceiling:

    python sweeps/hold_margin.py POLICY [POLICY ...]            # one line each; exit 1 if any is over
    python sweeps/hold_margin.py --first POLICY [POLICY ...]    # the first within it, on stdout

Why: the median swing of a grid is <= 10 deg exactly when at most half its targets swing past
10 deg, and a student swings past it at more targets than its teacher, never fewer in the runs
measured: up to 9 of 36 more for the pixel agent (docs/reproduction.md, "One agent"). So a teacher
that swings past 10 deg at more than a quarter of the targets (`--max-share 0.25`, half minus that
quarter) leaves its student no margin. The grid is the pixel agent's validation grid (72 targets,
-177.5..177.5 deg at 5 deg, 60 s each, from theta = 0), none of them the test grid's, so choosing a
teacher never looks at the test targets. ~2 s a policy on one thread."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

from fishrl.eval.metrics import yaw_grid_summary
from fishrl.eval.policies import policy_from_checkpoint
from fishrl.eval.suites import yaw_grid

STEP_DEG, OFFSET_DEG, SWING_DEG = 5.0, 2.5, 10.0


def swing_share(policy_path: Path) -> dict[str, float]:
    """The policy on the validation grid: the share of targets it swings past 10 deg (a target
    never settled counts as one), its median swing and how many targets it holds."""
    policy, obs = policy_from_checkpoint(policy_path)
    table, _ = yaw_grid(policy, obs, step_deg=STEP_DEG, offset_deg=OFFSET_DEG)
    swinging = (~table.settled.astype(bool)) | (table.sse_abs_max_deg > SWING_DEG)
    summary = yaw_grid_summary(table)
    return {
        "swinging": int(swinging.sum()),
        "targets": len(table),
        "share": float(swinging.mean()),
        "median_swing_deg": summary["median_swing_deg"],
        "held_5deg_last": summary["held_5deg_last"],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("policies", nargs="+", type=Path, metavar="POLICY", help="policy checkpoints (.pt)")
    parser.add_argument("--max-share", type=float, default=0.25, help="the ceiling on the share swinging (0.25)")
    parser.add_argument("--first", action="store_true", help="print the first policy within the ceiling, in order")
    args = parser.parse_args(argv)
    missing = [str(p) for p in args.policies if not p.is_file()]
    if missing:  # every path checked before any is scored
        parser.error(f"no policy checkpoint at {', '.join(missing)}")
    if not 0.0 <= args.max_share <= 1.0:
        parser.error(f"--max-share {args.max_share} must be in [0, 1]")
    torch.set_num_threads(1)
    over = 0
    for path in args.policies:
        m = swing_share(path)
        within = m["share"] <= args.max_share
        over += not within
        print(
            f"{path}: swings past {SWING_DEG:g} deg at {m['swinging']} of {m['targets']} validation targets "
            f"({m['share']:.0%}, ceiling {args.max_share:.0%}): {'within' if within else 'over'}; "
            f"median swing {m['median_swing_deg']:.1f} deg, held {m['held_5deg_last']:.0f}",
            file=sys.stderr if args.first else sys.stdout,
            flush=True,
        )
        if args.first and within:
            print(path)
            return 0
    if args.first:
        print(f"error: none of the {len(args.policies)} policies is within the ceiling", file=sys.stderr)
        return 1
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
