"""The structure the code promises: no import circles, a torch-free config tree and CLI front."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import load_tool

ROOT = Path(__file__).resolve().parents[1] / "fishrl"


def _import_graph() -> dict[str, set[str]]:
    """Module -> the fishrl modules it imports anywhere (top level or inside a function)."""
    mods = {}
    for f in ROOT.rglob("*.py"):
        name = ".".join(f.relative_to(ROOT.parent).with_suffix("").parts).removesuffix(".__init__")
        mods[name] = f
    graph = {}
    for name, f in mods.items():
        deps = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("fishrl"):
                deps |= {
                    f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in mods else node.module for a in node.names
                }
            elif isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name.startswith("fishrl")}
        graph[name] = {d for d in deps if d in mods and d != name}
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(u: str) -> list[str] | None:
        state[u] = 1
        path.append(u)
        for v in sorted(graph[u]):
            if state.get(v) == 1:
                return path[path.index(v) :] + [v]
            if v not in state and (found := visit(v)):
                return found
        state[u] = 2
        path.pop()
        return None

    for u in sorted(graph):
        if u not in state and (found := visit(u)):
            return found
    return None


def test_no_import_circle_in_the_package():
    graph = _import_graph()
    assert "fishrl.config" in graph and graph["fishrl.train"]  # the graph was read
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def test_the_cycle_finder_finds_a_circle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]


def test_config_tree_and_command_front_import_no_torch():
    """`fishrl-train --help` and config errors answer without loading torch or TorchRL."""
    heavy = "('torch', 'torchrl', 'numpy')"
    code = f"import sys, fishrl.config, fishrl.cli; print(sorted(m for m in {heavy} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


def test_the_command_front_and_the_sweep_report_import_no_hydra_pandas_or_torchrl():
    """`fishrl-* --help` (all five) loads neither Hydra, the schemas, pandas nor TorchRL:
    measured 2.3 and 3.2 s for fishrl-figures and fishrl-report --help where ~0.4 s is Python's start."""
    heavy = "('hydra', 'fishrl.config', 'pandas', 'torchrl', 'torch')"
    code = f"import sys, fishrl.cli, fishrl.report; print(sorted(m for m in {heavy} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


def test_each_command_help_names_its_own_presets_and_groups():
    """`--help` is the command's own page: every preset with its purpose, its groups' options as
    conf/ holds them (a new experiment, reward or suite must be added to the page), exit code 0."""
    conf = ROOT.parent / "conf"
    bin_dir = Path(sys.executable).parent
    pages = {
        "fishrl-train": ("experiment", "reward", "task", "obs", "logger", "buffer", "fish"),
        "fishrl-eval": ("eval", "controller", "fish"),
        "fishrl-simulate": ("input", "fish"),
    }
    for command, groups in pages.items():
        result = subprocess.run([str(bin_dir / command), "--help"], capture_output=True, text=True, timeout=60)
        assert result.returncode == 0, result.stderr
        assert "powered by Hydra" not in result.stdout
        for group in groups:
            for option in sorted(p.stem for p in (conf / group).glob("*.yaml")):
                assert option in result.stdout, (command, group, option)
    train_page = subprocess.run([str(bin_dir / "fishrl-train"), "--help"], capture_output=True, text=True).stdout
    for study in sorted(p.stem for p in (conf / "experiment" / "ablations").glob("*.yaml")):
        assert study in train_page, study  # the studies' presets are named too, under ablations/
    assert "controller:" not in train_page and "input:" not in train_page  # other commands' groups stay out


def test_the_figures_and_the_evaluation_metrics_load_no_torch():
    """`fishrl-figures` draws from tables: it and `fishrl.eval.metrics` (the summaries it shares
    with training's validation) load neither torch nor TorchRL (~5 s of `--help` when they did)."""
    heavy = "('torch', 'torchrl', 'tensordict')"
    code = f"import sys, fishrl.figures, fishrl.eval.metrics; print(sorted(m for m in {heavy} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


LONG_MODULE_LINES = 400


def test_a_module_over_400_lines_says_in_its_docstring_why_it_is_one():
    """One concept per module, small enough to read whole: a longer one names its reason in its
    docstring ("Long because ..."), so the length is a choice a reader can judge, not a count met."""
    texts = {str(f.relative_to(ROOT.parent)): f.read_text() for f in ROOT.rglob("*.py")}
    assert len(texts) > 50  # the package was read
    long = [f for f, text in texts.items() if len(text.splitlines()) > LONG_MODULE_LINES]
    assert [f for f in long if "Long because" not in (ast.get_docstring(ast.parse(texts[f])) or "")] == []


def test_the_one_loop_enters_its_checkpoints_at_two_names_and_knows_no_learner():
    """train.py is the one loop: run/checkpoint.py's parts sit behind `seed_everything` + `Checkpointer`,
    and it builds the training env and its learner from the registry alone (no collection, agent,
    buffer or DAgger import: those are the learners'); distill.py keeps the DAgger maths, without a
    file write."""
    used: dict[str, set[str]] = {}
    for node in ast.walk(ast.parse((ROOT / "train.py").read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("fishrl."):
            used.setdefault(node.module, set()).update(a.name for a in node.names)
    assert used["fishrl.run.checkpoint"] == {"Checkpointer", "seed_everything"}
    assert used["fishrl.learner"] == {"LEARNERS", "PLUG_INS", "Learner", "learner_name"}
    assert used["fishrl.collect"] == {"make_train_env"}
    assert not {"fishrl.rl", "fishrl.distill", "fishrl.agents", "fishrl.replay"} & set(used)
    distill = (ROOT / "distill.py").read_text()
    assert not [word for word in ("open(", "write_text", "to_csv", "save_policy", "FORMAT") if word in distill]


def test_every_shipped_learner_is_registered_where_it_is_defined():
    """What `fishrl.train.make_learner` can pick: each learner under its name, in its own module."""
    from fishrl.train import learners

    where = {name: cls.__module__ for name, cls in learners().items()}
    assert where == {"rl": "fishrl.rl", "distill": "fishrl.distill"}


@pytest.mark.slow
@pytest.mark.parametrize(
    "overrides",
    [
        ["experiment=debug"],
        ["experiment=ablations/hold_pixels_fast", "env.num_envs=2", "collector.frames_per_batch=2", "obs.size=32"]
        + ["obs.rho=1.5", "distill.frames_per_iteration=8", "distill.updates_per_iteration=3"]
        + ["distill.batch_size=4", "distill.dataset_size=16", "distill.iterations=1", "validation.duration_s=2"],
    ],
    ids=["ddpg", "distill"],
)
def test_a_training_run_hands_the_whole_config_only_to_the_preflight_and_its_groups_to_few_modules(
    overrides, monkeypatch
):
    """The call-by-call walk of the config in a short run of each learner (`cfg_flow.trace`: the
    very config objects, method calls included): the loop hands the whole `TrainConfig` to the
    preflight alone (the learners, the env, the checkpointer get groups or plain values), and its
    groups make <= 30 stops in other modules with <= 8 climbs back up to a higher layer."""
    monkeypatch.chdir(ROOT.parent)  # the distilled preset names its teacher from the repository root
    got = load_tool("cfg_flow").trace([*overrides, "progress_bar=false", "torch_threads=1"])
    assert {callee for _, callee, _ in got["whole"]} == {"fishrl.run.preflight"}, got["whole"]
    walked = {m for _, m, _ in got["entries"]}
    assert {"fishrl.collect", "fishrl.run.checkpoint", "fishrl.envs.factory"} <= walked  # it was walked
    assert "fishrl.run.card" not in walked  # the card gets what the run is (`run_about`), not the config
    assert len(got["entries"]) <= 30 and len(got["ups"]) <= 8, (len(got["entries"]), len(got["ups"]))


def test_the_harness_forks_a_sweep_only_when_its_jobs_run_in_its_own_process():
    """tests/forkcli.py forks a `-m` command from its preloaded server only on Hydra's basic
    launcher (a forked parent made joblib's workers crawl, 335 s against 29 s); it reads the launcher
    from the command line and conf/tune/, so no other config may pick one."""
    import forkcli

    train = str(Path(sys.executable).parent / "fishrl-train")
    assert forkcli._forkable([train, "-m", "seed=0,1"]) == "train"
    assert forkcli._forkable([train, "-m", "seed=0,1", "hydra/launcher=basic"]) == "train"
    for other in ("hydra/launcher=joblib", "hydra/launcher=submitit_local", "+tune=yaw_hold"):
        assert forkcli._forkable([train, "-m", "seed=0,1", other]) is None, other
    assert forkcli._forkable([train, "seed=0", "hydra/launcher=joblib"]) == "train"  # one job: no workers
    conf = ROOT.parent / "conf"
    picks = {p.relative_to(conf).parts[0] for p in conf.rglob("*.yaml") if "override /hydra/launcher" in p.read_text()}
    assert picks == {"tune"}


def test_the_code_names_behaviour_not_the_issue_that_asked_for_it():
    """Code, configs, scripts and tests say what a thing does; an issue number is history a reader
    of the repository cannot open (the changelog and the docs' records keep it)."""
    import re

    pattern = re.compile(r"\bissues?[ -]?#?\d+", re.IGNORECASE)
    tree = ROOT.parent
    found = [
        f"{p.relative_to(tree)}:{n}"
        for folder in ("fishrl", "tests", "conf", "sweeps", "tools", "benchmarks")
        for p in sorted((tree / folder).rglob("*"))
        if p.suffix in (".py", ".yaml", ".sh", ".md") and p.is_file() and "torchrl_ddpg" not in p.parts
        for n, line in enumerate(p.read_text(errors="replace").splitlines(), 1)
        if pattern.search(line)
    ]
    assert found == []


def test_every_benchmark_script_imports(monkeypatch):
    """The benchmarks are scripts no other test runs: each imports (a module it needs moved or
    deleted fails here, not at the next `make bench`); their work is under `__main__`."""
    import importlib.util

    folder = ROOT.parent / "benchmarks"
    monkeypatch.syspath_prepend(str(folder))  # they import each other as a script's siblings
    scripts = sorted(folder.glob("*.py"))
    assert len(scripts) >= 8
    for script in scripts:
        spec = importlib.util.spec_from_file_location(f"benchmark_{script.stem}", script)
        assert spec is not None and spec.loader is not None
        spec.loader.exec_module(importlib.util.module_from_spec(spec))


def test_the_layout_page_names_every_package_and_top_level_module():
    """docs/layout.md is a newcomer's map: it must match the tree."""
    page = (ROOT.parent / "docs" / "layout.md").read_text()
    packages = [f"`fishrl/{p.parent.name}/`" for p in sorted(ROOT.glob("*/__init__.py"))]
    modules = [f"`{p.name}`" for p in sorted(ROOT.glob("*.py")) if p.name != "__init__.py"]
    assert len(packages) >= 8 and [name for name in packages + modules if name not in page] == []


# what a test module not named for a module of fishrl/ or a script of tools/ holds (docs/testing.md)
TEST_CONCEPTS = {
    "architecture": "the package's shape: imports, layers, who gets the config, this map",
    "presets": "conf/experiment/: every preset composes, names today's presets",
    "release": "the wheel and the sdist a release ships",
    "docs_site": "the MkDocs site builds and its links resolve",
    "sweeps": "sweeps/: the recipes end to end on tiny settings",
    "slurm": "sweeps on a real one-node SLURM cluster and a Ray cluster",
    "scripts": "the scripts of sweeps/ and tools/: a bad argument is a usage error",
}


def test_every_test_module_is_named_for_the_module_it_tests_or_a_named_concept():
    """tests/test_<name>.py holds the tests of fishrl's module or package <name> (any depth), of
    tools/<name>.py, or of a concept in TEST_CONCEPTS: the name says where a new test goes."""
    modules = {p.stem for p in ROOT.rglob("*.py")} | {p.parent.name for p in ROOT.rglob("__init__.py")}
    tools = {p.stem for p in (ROOT.parent / "tools").glob("*.py")}
    names = [p.stem.removeprefix("test_") for p in sorted((ROOT.parent / "tests").glob("test_*.py"))]
    assert len(names) > 30 and [n for n in names if n not in modules | tools | set(TEST_CONCEPTS)] == []
    page = (ROOT.parent / "docs" / "testing.md").read_text()
    assert [c for c in TEST_CONCEPTS if f"`test_{c}.py`" not in page] == []


def test_no_code_outside_a_suites_registration_asks_which_suite_it_is():
    """Each suite owns its case names, video titles, path, summary and figure (`eval.suites.Suite`):
    the evaluation, its CLI and validation never compare a suite's name."""
    import re

    from fishrl.config.evaluate import EVAL_SUITES

    names = "|".join(EVAL_SUITES)
    asks = re.compile(rf"""suite\s*(==|!=|in)\s*\(?["']({names})["']""")
    for module in ("eval/suites.py", "eval_cli.py", "eval/validation.py", "eval/rollout.py", "eval/policies.py"):
        found = asks.findall((ROOT / module).read_text())
        assert not found, (module, found)
