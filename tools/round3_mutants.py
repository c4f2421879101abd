"""Run-folder mutants: apply one edit that restores an old behaviour, run the test that
holds it (by name, in `HELD_IN`), restore the file; prints RED (the test caught it) or GREEN.
    python tools/round3_mutants.py [INDEX ...]
"""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
# the test modules of the mutated modules, where each mutant's test lives
HELD_IN = [
    f"tests/test_{name}.py"
    for name in ("envs", "eval", "collect", "tracking", "folder", "policies", "checkpoint", "figures", "sweeps")
]
MUTANTS = [
    (
        "fishrl/physics/params.py",
        "        return ParamView, (self.table,)\n",
        "        return object.__reduce__(self)\n",
        "gym_env_survives",
    ),
    (
        "fishrl/eval/suites.py",
        "    faulted = bool(roll.faulted[0])\n",
        "    faulted = False\n",
        "never_scored_as_a_settled",
    ),
    (
        "fishrl/eval/metrics.py",
        "    faulted = roll.faulted\n    rows = []\n",
        "    faulted = roll.faulted * False\n    rows = []\n",
        "faulted_grid_target",
    ),
    (
        "fishrl/eval/suites.py",
        '"final_abs_cte_cm": math.inf if faulted[b] else',
        '"final_abs_cte_cm":',
        "faulted_line_start",
    ),
    ("fishrl/collect.py", '& ~nxt.get(("info", "physics_fault")).reshape(done.shape)', "", "train_success"),
    (
        "fishrl/run/tracking.py",
        "        atomic_write_text(self.path, pd.DataFrame(self.rows).to_csv(index=False))",
        "        pd.DataFrame(self.rows).to_csv(self.path, index=False)",
        "never_leaves_an_empty",
    ),
    (
        "fishrl/run/tracking.py",
        "    except pd.errors.EmptyDataError:\n",
        "    except ZeroDivisionError:\n",
        "empty_metrics_file",
    ),
    ("fishrl/run/folder.py", "    if not links:\n        return\n", "    return\n", "symlink_inside"),
    ("fishrl/run/folder.py", " | os.O_NOFOLLOW", "", "never_opens_a_linked"),
    # (9) the unguarded load allocates the declared 19.6 GB before failing: minutes, and most of the RAM
    ("fishrl/agents/checkpoint.py", "    if declared > widest:", "    if False:", "crafted_contents"),
    (
        "fishrl/run/checkpoint.py",
        '    counters["frames"]  # noqa',
        '    return dict(counters)\n    counters["frames"]  # noqa',
        "not_counts",
    ),
    ("fishrl/cli.py", '    if not given & {"results", "runs"}:', "    if False:", "nothing_to_draw"),
    (
        "tests/test_sweeps.py",
        "    except ModuleNotFoundError:\n        return False\n",
        "    except ZeroDivisionError:\n        return False\n",
        "namespace_is_absent",
    ),
]
only = sys.argv[1:]
for i, (f, old, new, k) in enumerate(MUTANTS):
    if only and str(i) not in only:
        continue
    p = ROOT / f
    text = p.read_text()
    assert text.count(old) >= 1, (f, old)
    p.write_text(text.replace(old, new, 1))
    try:
        r = subprocess.run(
            [
                str(ROOT / ".venv/bin/python"),
                "-m",
                "pytest",
                "-q",
                "-x",
                *HELD_IN,
                "-k",
                k,
                "-p",
                "no:cacheprovider",
            ],
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        last = r.stdout.strip().splitlines()[-1]
        verdict = {0: "GREEN (mutant survived!)", 1: "RED"}.get(r.returncode, f"ERROR (pytest exit {r.returncode})")
        print(f"{i} {k}: {verdict} | {last}", flush=True)
    finally:
        p.write_text(text)
