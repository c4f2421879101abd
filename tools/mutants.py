"""Mutation testing: does the suite notice when the code is wrong?

Each mutant is one small change to one expression of a module (a comparison flipped, an operator
swapped, a constant nudged, a `not` dropped, `and` for `or`, True for False); the tests of that
module run against it and the mutant is *killed* when they fail (or time out). A survivor is either
a missing test or an equivalent mutant (one that changes nothing observable); the report lists each
survivor so a person can say which.

Guided by coverage (as mutmut is): each test of a module's stages first runs once, unmutated, under
coverage.py (subprocesses included), and each mutant then runs only the tests that execute its
statement, since no other test can see it. A mutant no test executes survives without a run and is
marked so. The physics kernels are compiled by numba, invisible to coverage, so physics mutants
run every test of their stages (`UNGUIDED`; `--unguided` does the same for any module).

    python tools/mutants.py                                  # every module in MODULES (hours here)
    python tools/mutants.py fishrl/reward.py fishrl/tasks    # some of them
    python tools/mutants.py fishrl/eval/metrics.py --max 30 --seed 1   # a reproducible sample
    python tools/mutants.py fishrl/run/checkpoint.py --jobs 2        # two mutants at a time (one core each)
    python tools/mutants.py fishrl/eval/metrics.py --max 48 --seed 1 --start 30   # grow the sample above
    make mutants                                             # the same as the first line

Writes `<out>/mutants.md` (per module: mutants, killed, survived, kill rate, wall time; then every
survivor as "file:line `before` -> `after`") and `<out>/mutants.csv`, and prints the table.

Our own ~400 lines rather than mutmut or cosmic-ray: no dependency but coverage.py, each mutant is a
source edit anyone can redo by hand from its line in the report, the module -> tests map below keeps each
run to the tests that exercise the module, and each test run gets a fresh bytecode and numba cache
so no stale compiled code hides a mutant.
"""

from __future__ import annotations

import argparse
import ast
import copy
import os
import random
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# module (file or folder) -> the test stages that exercise it, fast first: a mutant is killed by
# the first stage that fails, so only the mutants the fast tests miss pay for the slow ones
MODULES: dict[str, list[list[str]]] = {
    "fishrl/reward.py": [["tests/test_tasks.py", "tests/test_envs.py"]],
    "fishrl/tasks": [["tests/test_tasks.py", "tests/test_envs.py"]],
    "fishrl/envs/core.py": [["tests/test_envs.py"]],
    "fishrl/physics": [["tests/test_physics.py"], ["tests/test_envs.py"]],  # the env reads physics' layout
    "fishrl/run/checkpoint.py": [
        [
            "tests/test_train.py",
            "tests/test_checkpoint.py",
            "tests/test_rl.py",
            "tests/test_cli.py",
            "-k",
            "(resume or corrupt or generation or disk) and not sigkill and not joblib",
        ],
        ["tests/test_checkpoint.py", "tests/test_signals.py", "-k", "sigkill or joblib"],
    ],
    "fishrl/eval": [
        ["tests/test_eval.py", "tests/test_validation.py", "tests/test_metrics.py", "-m", "not slow"],
        ["tests/test_eval.py", "tests/test_validation.py", "tests/test_sweeps.py", "-m", "slow"],
    ],
}

# modules whose mutants run every test of each stage: numba compiles the physics kernels, so
# coverage.py never sees their lines run; the others run only the tests that execute the mutant
UNGUIDED = {"fishrl/physics"}

SWAP_CMP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq, ast.NotEq: ast.Eq}
SWAP_CMP |= {ast.Is: ast.IsNot, ast.IsNot: ast.Is, ast.In: ast.NotIn, ast.NotIn: ast.In}
SWAP_BIN = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult, ast.Pow: ast.Mult}
SWAP_BIN |= {ast.FloorDiv: ast.Mult, ast.Mod: ast.FloorDiv}


@dataclass
class Mutant:
    file: Path
    line: int
    before: str
    after: str
    source: str  # the whole mutated module
    lines: range = range(0)  # its statement's lines: a test that runs none of them cannot kill it


def _docstring_nodes(tree: ast.AST) -> set[int]:
    ids = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            if isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
                ids.add(id(body[0].value))
    return ids


def _variants(node: ast.AST) -> list[ast.AST]:
    """The mutated copies of one node (empty when no operator applies)."""
    out = []
    if isinstance(node, ast.Compare):
        for i, op in enumerate(node.ops):
            if type(op) in SWAP_CMP:
                m = copy.deepcopy(node)
                m.ops[i] = SWAP_CMP[type(op)]()
                out.append(m)
    elif isinstance(node, ast.BinOp) and type(node.op) in SWAP_BIN:
        m = copy.deepcopy(node)
        m.op = SWAP_BIN[type(node.op)]()
        out.append(m)
    elif isinstance(node, ast.BoolOp):
        m = copy.deepcopy(node)
        m.op = ast.Or() if isinstance(node.op, ast.And) else ast.And()
        out.append(m)
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.Not, ast.USub)):
        out.append(copy.deepcopy(node.operand))
    elif isinstance(node, ast.Constant) and type(node.value) in (int, float, bool):
        v = node.value
        new = (not v) if isinstance(v, bool) else (v + 1 if isinstance(v, int) else (v * 2 if v else 1.0))
        out.append(ast.copy_location(ast.Constant(new), node))
    return out


def _in_annotation(node: ast.AST) -> bool:
    """True inside a type annotation (never run under `from __future__ import annotations`)."""
    while (parent := getattr(node, "parent", None)) is not None:
        if (
            isinstance(parent, ast.arg)
            or node is getattr(parent, "annotation", None)
            or node is getattr(parent, "returns", None)
        ):
            return True
        node = parent
    return False


def mutants_of(file: Path) -> list[Mutant]:
    source = file.read_text()
    tree = ast.parse(source)
    skip = _docstring_nodes(tree)
    for node in ast.walk(tree):  # each node's parent, to skip annotations and f-string parts below
        for child in ast.iter_child_nodes(node):
            child.parent = node  # type: ignore[attr-defined]
    found = []
    for node in ast.walk(tree):
        if id(node) in skip or not hasattr(node, "lineno"):
            continue
        parent = getattr(node, "parent", None)
        if isinstance(parent, (ast.JoinedStr, ast.FormattedValue)) or _in_annotation(node):
            continue
        for variant in _variants(node):
            before = ast.get_source_segment(source, node) or ast.unparse(node)
            holder, field, index = _slot(parent, node)
            if holder is None:
                continue
            original = getattr(holder, field)
            if index is None:
                setattr(holder, field, variant)
            else:
                original[index] = variant
            mutated = ast.unparse(tree)
            if index is None:
                setattr(holder, field, original)
            else:
                original[index] = node
            stmt = _statement_of(node)
            lines = range(min(stmt.lineno, node.lineno), max(stmt.lineno, node.end_lineno or node.lineno) + 1)
            found.append(
                Mutant(file, node.lineno, before.splitlines()[0][:90], ast.unparse(variant)[:90], mutated, lines)
            )
    return found


def _statement_of(node: ast.AST) -> ast.AST:
    while not isinstance(node, ast.stmt) and getattr(node, "parent", None) is not None:
        node = node.parent
    return node


def _slot(parent: ast.AST | None, node: ast.AST):
    """Where `node` hangs in `parent`: (parent, field, list index or None)."""
    if parent is None:
        return None, None, None
    for field, value in ast.iter_fields(parent):
        if value is node:
            return parent, field, None
        if isinstance(value, list) and any(v is node for v in value):
            return parent, field, next(i for i, v in enumerate(value) if v is node)
    return None, None, None


COPIED = ("fishrl", "tests", "conf", "sweeps", "pyproject.toml")


def _test_env(work: Path, cache: str | None = None, threads: int = 0) -> dict[str, str]:
    """The environment of a pytest run in the copy `work` (first on the path, for the CLIs'
    subprocesses too): `cache` a fresh bytecode and numba cache; `threads` > 0 caps OpenMP/numba
    threads (parallel jobs would otherwise oversubscribe the cores)."""
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    env["PYTHONPATH"] = os.pathsep.join([str(work), env.get("PYTHONPATH", "")])
    if cache:
        env |= {"PYTHONPYCACHEPREFIX": cache, "NUMBA_CACHE_DIR": cache}
    if threads:
        env |= {"OMP_NUM_THREADS": str(threads), "MKL_NUM_THREADS": str(threads), "NUMBA_NUM_THREADS": str(threads)}
    return env


def run_tests(work: Path, args: list[str], timeout: float, threads: int = 0) -> tuple[bool, float]:
    """True when the tests pass in the copy `work` (`_test_env`, a fresh cache for each run)."""
    with tempfile.TemporaryDirectory() as cache:
        env = _test_env(work, cache, threads)
        t = time.perf_counter()
        try:
            result = subprocess.run(
                [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *args],
                cwd=work,
                env=env,
                capture_output=True,
                timeout=timeout,
            )
            passed = result.returncode == 0
        except subprocess.TimeoutExpired:
            passed = False  # a mutant that hangs the tests is caught by them
        return passed, time.perf_counter() - t


def test_ids(work: Path, args: list[str]) -> list[str]:
    """The test ids one stage selects (pytest's collection, with its -k/-m filters applied)."""
    out = subprocess.run(
        [sys.executable, "-m", "pytest", "--co", "-q", "-p", "no:cacheprovider", *args],
        cwd=work,
        env=_test_env(work),
        capture_output=True,
        text=True,
        check=True,
    )
    return [line for line in out.stdout.splitlines() if "::" in line]


def covered_lines(work: Path, test: str, files: list[Path], timeout: float, threads: int) -> dict[Path, set[int]]:
    """The lines of `files` that one test runs, its subprocesses included (coverage.py's
    `patch = subprocess`); raises when the test fails on the unmutated code."""
    import coverage  # the dev extra; only the guided modules need it

    # ignore_cleanup_errors: a killed test's orphaned workers may still write their data as it goes
    with tempfile.TemporaryDirectory(ignore_cleanup_errors=True) as tmp:
        rc = Path(tmp) / "coveragerc"
        rc.write_text(
            f"[run]\nparallel = true\npatch = subprocess\ndata_file = {tmp}/.coverage\nsource = {work / 'fishrl'}\n"
        )
        cmd = [
            sys.executable,
            "-m",
            "coverage",
            "run",
            f"--rcfile={rc}",
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
        ]
        env = _test_env(work, tmp, threads)
        result = subprocess.run([*cmd, test], cwd=work, env=env, capture_output=True, text=True, timeout=timeout)
        if result.returncode != 0:
            raise RuntimeError(f"{test} fails on the unmutated code under coverage:\n{result.stdout[-2000:]}")
        lines: dict[Path, set[int]] = {f: set() for f in files}
        for path in Path(tmp).glob(".coverage*"):  # one data file per process
            data = coverage.CoverageData(basename=str(path))
            try:
                data.read()
                for f in files:
                    lines[f] |= set(data.lines(str(f)) or ())
            except coverage.exceptions.DataError:  # a killed process's partial file: nothing to read
                continue
        return lines


def files_of(work: Path, module: str) -> list[Path]:
    path = work / module
    return sorted(path.rglob("*.py")) if path.is_dir() else [path]


def _write_report(out: Path, rows: list[tuple], survivors: list[tuple]) -> list[str]:
    lines = [
        "| module | mutants | run (sample) | killed | survived | of them run by no test | kill rate | wall |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    lines += [
        f"| `{m}` | {t} | {n} | {k} | {s} | {u} | {r:.0f} % | {w / 60:.1f} min |" for m, t, n, k, s, u, r, w in rows
    ]
    lines += ["", "Survivors (a missing test, or an equivalent mutant: say which):", ""]
    lines += [f"- `{w}` `{b}` -> `{a}`" for _, w, b, a in survivors]
    (out / "mutants.md").write_text("\n".join(lines) + "\n")
    (out / "mutants.csv").write_text(
        "module,mutants,run,killed,survived,run_by_no_test,kill_rate,wall_s\n"
        + "".join(f"{m},{t},{n},{k},{s},{u},{r:.1f},{w:.0f}\n" for m, t, n, k, s, u, r, w in rows)
    )
    return lines


class _Pool:
    """Tests one module's mutants, each in whichever copy of the package is free (one per job).
    With a coverage map, each stage runs only its tests that execute the mutant's statement."""

    def __init__(self, works, stages, base_s, timeout, threads, module, n, stage_ids=None, coverage_map=None):
        self.root, self.free, self.lock = works[0], list(works), threading.Lock()
        self.stages, self.base_s, self.timeout, self.threads = stages, base_s, timeout, threads
        self.stage_ids, self.coverage_map = stage_ids, coverage_map
        self.module, self.n, self.done, self.killed, self.survivors, self.unrun = module, n, 0, 0, [], 0

    def stages_for(self, m: Mutant) -> list[list[str]]:
        if self.coverage_map is None:
            return self.stages

        def runs(test: str) -> bool:
            return any(line in self.coverage_map[test][m.file] for line in m.lines)

        return [chosen for ids in self.stage_ids if (chosen := [t for t in ids if runs(t)])]

    def test(self, m: Mutant) -> None:
        stages = self.stages_for(m)
        with self.lock:
            work = self.free.pop()
        file = work / m.file.relative_to(self.root)
        original = file.read_text()
        try:
            file.write_text(m.source)
            passed = all(
                run_tests(work, tests, max(self.timeout, 5 * sum(self.base_s)), self.threads)[0] for tests in stages
            )
        finally:
            file.write_text(original)
            with self.lock:
                self.free.append(work)
        where = f"{m.file.relative_to(self.root)}:{m.line}"
        with self.lock:
            self.done += 1
            self.killed += not passed
            self.unrun += not stages
            note = " (no test runs this line)" if not stages else ""
            if passed:
                self.survivors.append((self.module, where, m.before, m.after + note))
            verdict = "SURVIVED" if passed else "killed  "
            n_tests = sum(map(len, stages)) if self.coverage_map is not None else "all"
            print(
                f"[{self.module} {self.done}/{self.n}] {verdict} {where}  {m.before} -> {m.after}{note}"
                f"  [{n_tests} tests]",
                flush=True,
            )


def coverage_map(works, module, stages, files, timeout, threads, jobs) -> tuple[list[list[str]], dict]:
    """Each stage's test ids, and for each test the lines of the module's files it runs."""
    stage_ids = [test_ids(works[0], tests) for tests in stages]
    every = [t for ids in stage_ids for t in ids]
    t0 = time.perf_counter()
    with ThreadPoolExecutor(jobs) as executor:
        maps = list(executor.map(lambda t: covered_lines(works[0], t, files, timeout, threads), every))
    print(f"{module}: coverage of its {len(every)} tests mapped in {time.perf_counter() - t0:.0f} s", flush=True)
    return stage_ids, dict(zip(every, maps))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("modules", nargs="*", default=list(MODULES), help="keys of MODULES (default: all)")
    parser.add_argument("--max", type=int, default=0, help="at most this many mutants per module (0: all)")
    parser.add_argument("--seed", type=int, default=0, help="which sample --max draws")
    parser.add_argument("--start", type=int, default=0, help="skip the sample's first START mutants (run before)")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per test run")
    parser.add_argument("--unguided", action="store_true", help="run every stage's tests on every mutant")
    parser.add_argument("--jobs", type=int, default=1, help="mutants tested at a time, each in its own copy")
    parser.add_argument("--out", default="outputs/mutants")
    args = parser.parse_args()
    if args.jobs < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    unknown = [m for m in args.modules if m not in MODULES]
    if unknown:
        parser.error(f"unknown module(s) {unknown}; choose from {list(MODULES)}")
    out = ROOT / args.out
    out.mkdir(parents=True, exist_ok=True)
    threads = max(1, (os.cpu_count() or 1) // args.jobs) if args.jobs > 1 else 0
    works = []  # one copy of the package and tests per job: mutants are written there, never into the tree
    for _ in range(args.jobs):
        works.append(Path(tempfile.mkdtemp(prefix="fishrl-mutants-")))
        for name in COPIED:
            (shutil.copytree if (ROOT / name).is_dir() else shutil.copy)(ROOT / name, works[-1] / name)
    rows, survivors, lines = [], [], []
    for module in args.modules:
        stages = MODULES[module]
        files = files_of(works[0], module)
        mutants = [m for f in files for m in mutants_of(f)]
        total = len(mutants)
        if args.max and total > args.max:
            mutants = random.Random(args.seed).sample(mutants, args.max)
        mutants = mutants[args.start :]  # a larger sample's new part (a seed's samples share their prefix)
        guidance, base_s = (), []  # guided: (stage test ids, coverage map); unguided: the stages' times
        if module not in UNGUIDED and not args.unguided:  # maps every test once, unmutated; fails if one does
            guidance = coverage_map(works, module, stages, files, args.timeout, threads, args.jobs)
        else:
            for tests in stages:
                ok, seconds = run_tests(works[0], tests, args.timeout, threads)
                if not ok:
                    sys.exit(f"{module}: its tests fail on the unmutated code ({' '.join(tests)}); fix that first")
                base_s.append(seconds)
            print(f"{module}: unmutated test stages pass in " + ", ".join(f"{s:.0f} s" for s in base_s), flush=True)
        pool = _Pool(works, stages, base_s, args.timeout, threads, module, len(mutants), *guidance)
        t0 = time.perf_counter()
        with ThreadPoolExecutor(args.jobs) as executor:
            list(executor.map(pool.test, mutants))  # list(): re-raises a worker's exception here
        wall = time.perf_counter() - t0
        killed = pool.killed
        survivors += pool.survivors
        rate = 100.0 * killed / len(mutants) if mutants else float("nan")
        rows.append((module, total, len(mutants), killed, len(mutants) - killed, pool.unrun, rate, wall))
        lines = _write_report(out, rows, survivors)  # after every module: a stopped run keeps what it measured
    for work in works:
        shutil.rmtree(work, ignore_errors=True)
    print("\n".join(lines[: len(rows) + 2]))
    print(f"wrote {out / 'mutants.md'}")


if __name__ == "__main__":
    main()
