"""Does a hold teacher leave its student room under the hold targets? Two shares of a validation
grid's targets, each against a ceiling: those the teacher swings past 10 deg after settling, and
those where its largest abs(theta_e) over the last 30 s is beyond 4 deg:

    python sweeps/hold_margin.py POLICY [POLICY ...]            # one line each; exit 1 if any is over
    python sweeps/hold_margin.py --first POLICY [POLICY ...]    # the first within both, on stdout

Why: a student swings and wanders more than its teacher, never less in the runs measured
(docs/reproduction.md, "One agent"). The median swing is <= 10 deg exactly when at most half the
targets swing past 10 deg, and the pixel students swung past it at up to 9 of 36 targets more than
their teachers: so at most a quarter (`--max-swinging 0.25`). The hold target is within 5 deg over
the last 30 s, and every teacher whose pixel student held 36 of 36 was within 4 deg at every
target, where one beyond 4 deg at 10 of 72 taught a student that held 28: so at most 1 in 20
beyond 4 deg (`--max-loose 0.05`). The grid is the student's own validation grid, read from
experiment=agent_pixels_hold_fast with its fish and simulator (72 targets, -177.5..177.5 deg at
5 deg, 60 s each, from theta = 0), none of them the test grid's, so choosing a teacher never looks
at the test targets. ~2 s a policy on one thread."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

from fishrl.cli import load_config
from fishrl.eval.policies import policy_from_checkpoint
from fishrl.eval.suites import yaw_grid

STUDENT = "agent_pixels_hold_fast"  # the preset whose validation grid, fish and sim check its teachers
SWING_DEG, LOOSE_DEG = 10.0, 4.0  # the swing target; one degree inside the hold target's 5


def margins(policy_path: Path, student) -> dict[str, int]:
    """The policy on the student's validation grid (`student`: its typed fishrl-train config): the
    counts of targets that swing past 10 deg (one never settled counts) and that end looser than
    4 deg over the last 30 s."""
    policy, obs = policy_from_checkpoint(policy_path)
    val = student.validation
    table, _ = yaw_grid(
        policy,
        obs,
        student.fish,
        student.sim,
        val.duration_s,
        val.step_deg,
        student.task.threshold_deg,
        offset_deg=val.offset_deg,
    )
    swinging = (~table.settled.astype(bool)) | (table.sse_abs_max_deg > SWING_DEG)
    loose = table.last_abs_max_deg > LOOSE_DEG
    return {"targets": len(table), "swinging": int(swinging.sum()), "loose": int(loose.sum())}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("policies", nargs="+", type=Path, metavar="POLICY", help="policy checkpoints (.pt)")
    parser.add_argument("--max-swinging", type=float, default=0.25, help="ceiling on the share past 10 deg (0.25)")
    parser.add_argument("--max-loose", type=float, default=0.05, help="ceiling on the share beyond 4 deg (0.05)")
    parser.add_argument("--first", action="store_true", help="print the first policy within both, in order")
    args = parser.parse_args(argv)
    missing = [str(p) for p in args.policies if not p.is_file()]
    if missing:  # every path checked before any is scored
        parser.error(f"no policy checkpoint at {', '.join(missing)}")
    for name in ("max_swinging", "max_loose"):
        if not 0.0 <= getattr(args, name) <= 1.0:
            parser.error(f"--{name.replace('_', '-')} {getattr(args, name)} must be in [0, 1]")
    torch.set_num_threads(1)
    student = load_config("train", [f"experiment={STUDENT}"])[1]
    over = 0
    for path in args.policies:
        m = margins(path, student)
        n = m["targets"]
        within = m["swinging"] <= args.max_swinging * n and m["loose"] <= args.max_loose * n
        over += not within
        print(
            f"{path}: of {n} validation targets, past {SWING_DEG:g} deg at {m['swinging']} "
            f"(ceiling {args.max_swinging:.0%}), beyond {LOOSE_DEG:g} deg in the last 30 s at {m['loose']} "
            f"(ceiling {args.max_loose:.0%}): {'within' if within else 'over'}",
            file=sys.stderr if args.first else sys.stdout,
            flush=True,
        )
        if args.first and within:
            print(path)
            return 0
    if args.first:
        print(f"error: none of the {len(args.policies)} policies is within both ceilings", file=sys.stderr)
        return 1
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
