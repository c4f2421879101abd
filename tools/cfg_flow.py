"""Follow `cfg` from fishrl-train's entry through the package, statically.

    python tools/cfg_flow.py            # the counts, then every module entry in call order
    python tools/cfg_flow.py --quiet    # the counts only

How it counts (the AST, no import of fishrl):
- a module's layer is its longest import path down to a module that imports no other fishrl
  module (layer 0), over every import in the file, top level or inside a function;
- from `fishrl.cli.train` on, every call whose arguments carry the config (a name that holds it, or
  an attribute or item of one: `cfg`, `cfg.agent`, `val = cfg.validation; f(val)`) is resolved to
  a fishrl function or class (through the module's imports and its own definitions) and followed
  into the parameter that receives it, depth first, each (function, parameter) once;
- a **module entry** is such a call site whose callee lives in another module;
- a **call back up** is an entry that goes into a higher layer than the module the previous entry
  (in depth-first call order) went into: the reader climbs back up the stack of layers.
Calls through attributes of objects (`self.x(...)`, `checkpointer.save(...)`) are not resolved: the
count follows the config where it is passed, not where an object keeps it. A registry call,
`LEARNERS[name](cfg, ...)`, is followed into every class `@LEARNERS.add(...)` decorates.
"""

from __future__ import annotations

import argparse
import ast
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "fishrl"  # --package another checkout's, for a before/after
ENTRY = ("fishrl.cli", "train")
LEAVES = False  # --leaves: a value read from the config (`cfg.seed`) carries it too


@cache
def sources() -> dict[str, ast.Module]:
    out = {}
    for f in PACKAGE.rglob("*.py"):
        name = ".".join(f.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        out[name] = ast.parse(f.read_text())
    return out


def _import_targets(module: str, node: ast.ImportFrom) -> dict[str, tuple[str, str]]:
    """local name -> (module, name) for `from fishrl.x import y [as z]`; a submodule maps to (sub, "")."""
    mods = sources()
    base = node.module or ""
    if node.level:  # relative import
        parts = module.split(".")[: -node.level] if module in mods else module.split(".")
        base = ".".join(parts + ([base] if base else []))
    out = {}
    for a in node.names:
        full = f"{base}.{a.name}"
        out[a.asname or a.name] = (full, "") if full in mods else (base, a.name)
    return out


@cache
def names_of(module: str) -> dict[str, tuple[str, str]]:
    """Every fishrl name a module can call: its imports (anywhere in the file) and its own defs."""
    tree = sources()[module]
    out: dict[str, tuple[str, str]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("fishrl")):
            out.update(_import_targets(module, node))
        elif isinstance(node, ast.Import):
            out.update({a.asname or a.name: (a.name, "") for a in node.names if a.name.startswith("fishrl")})
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out[node.name] = (module, node.name)
    return out


def import_graph() -> dict[str, set[str]]:
    mods = sources()
    return {m: {t for t, _ in names_of(m).values() if t in mods and t != m} for m in mods}


@cache
def layers() -> dict[str, int]:
    graph = import_graph()

    @cache
    def layer(m: str) -> int:
        return 1 + max((layer(d) for d in graph[m]), default=-1)

    return {m: layer(m) for m in graph}


def resolve(module: str, name: str) -> tuple[str, ast.FunctionDef] | None:
    """(module, def) of a fishrl function or a class's __init__, following re-exports."""
    seen = set()
    while (module, name) not in seen:
        seen.add((module, name))
        tree = sources().get(module)
        if tree is None:
            return None
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name == name:
                return module, node
            if isinstance(node, ast.ClassDef) and node.name == name:
                init = next((b for b in node.body if isinstance(b, ast.FunctionDef) and b.name == "__init__"), None)
                return (module, init) if init else None
        if name not in names_of(module) or names_of(module)[name] == (module, name):
            return None
        module, name = names_of(module)[name]
    return None


@cache
def config_nodes() -> dict[str, dict[str, str]]:
    """Each dataclass of the package -> {field: the dataclass it holds, or "Any"} (bases' fields too)."""
    own, bases = {}, {}
    for tree in sources().values():
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef) and any("dataclass" in ast.unparse(d) for d in node.decorator_list):
                own[node.name] = {
                    s.target.id: ast.unparse(s.annotation)
                    for s in node.body
                    if isinstance(s, ast.AnnAssign) and isinstance(s.target, ast.Name)
                }
                bases[node.name] = [b.id for b in node.bases if isinstance(b, ast.Name)]

    def fields(name: str) -> dict[str, str]:
        out = {}
        for base in bases.get(name, []):
            out.update(fields(base) if base in own else {})
        return {**out, **own.get(name, {})}

    out = {}
    for name in own:
        out[name] = {}
        for key, annotation in fields(name).items():
            node = _node_type(annotation, own)
            if node:
                out[name][key] = node
    return out


def _node_type(annotation: str, classes) -> str | None:
    """The config class an annotation names (`AgentConfig`, `TrainConfig | DictConfig`), "Any", or None."""
    for part in annotation.replace('"', "").replace("'", "").split("|"):
        part = part.strip()
        if part in classes or part == "Any":
            return part
    return None


def _type(expr: ast.expr, held: dict[str, str]) -> str | None:
    """The config node an expression holds: a held name, or an attribute of one that is itself a node
    (`cfg.agent`); a leaf (`cfg.seed`, `cfg.agent.lr`) or an item carries no config."""
    if isinstance(expr, ast.Starred):
        return _type(expr.value, held)
    if isinstance(expr, ast.Name):
        return held.get(expr.id)
    if isinstance(expr, (ast.Attribute, ast.Subscript)):
        outer = _type(expr.value, held)
        node = config_nodes().get(outer or "", {}).get(expr.attr) if isinstance(expr, ast.Attribute) else None
        return node or ("leaf" if LEAVES and outer else None)
    return None


def _callee(module: str, func: ast.expr) -> tuple[str, str] | None:
    """The (module, name) a call's function names: `f`, `mod.f`, `pkg.mod.f`."""
    known = names_of(module)
    if isinstance(func, ast.Name) and func.id in known:
        return known[func.id]
    if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) and func.value.id in known:
        target, inner = known[func.value.id]
        return (target, func.attr) if not inner else None
    return None


@cache
def registered(registry: tuple[str, str]) -> list[tuple[str, str]]:
    """The (module, class) of every class decorated `@REG.add(...)`, REG the (module, name) given."""
    out = []
    for other, tree in sources().items():
        for node in tree.body:
            if isinstance(node, ast.ClassDef):
                for deco in node.decorator_list:
                    func = deco.func if isinstance(deco, ast.Call) else None
                    if isinstance(func, ast.Attribute) and func.attr == "add" and isinstance(func.value, ast.Name):
                        if names_of(other).get(func.value.id) == registry:
                            out.append((other, node.name))
    return out


def _callees(module: str, func: ast.expr) -> list[tuple[str, str]]:
    """What a call may enter: the one function it names, or a registry's classes (`REG[key](...)`)."""
    if isinstance(func, ast.Subscript) and isinstance(func.value, ast.Name):
        return registered(names_of(module).get(func.value.id, (module, func.value.id)))
    callee = _callee(module, func)
    return [callee] if callee else []


@dataclass
class Flow:
    entries: list[tuple[str, str, str]] = field(default_factory=list)  # (caller module, callee module, callee)
    seen: set[tuple[str, str, str]] = field(default_factory=set)

    def follow(self, module: str, fn: ast.FunctionDef, params: list[tuple[str, str]]) -> None:
        """Walk `fn`'s calls once for all the config nodes it is handed (`params`: name, type), so a
        call that gets several of them (`suite_rollout(policy, obs, fish, sim, ...)`) is one entry."""
        fresh = [(p, t) for p, t in params if (module, fn.name, p) not in self.seen]
        if not fresh:
            return
        self.seen.update((module, fn.name, p) for p, _ in fresh)
        held = dict(fresh)
        for node in ast.walk(fn):  # names assigned a config node carry it too (`val = cfg.validation`)
            if isinstance(node, ast.Assign) and (t := _type(node.value, held)):
                held |= {target.id: t for target in node.targets if isinstance(target, ast.Name)}
        calls = sorted((n for n in ast.walk(fn) if isinstance(n, ast.Call)), key=lambda n: (n.lineno, n.col_offset))
        for call, callee in ((c, callee) for c in calls for callee in _callees(module, c.func)):
            found = resolve(*callee)
            if found is None:
                continue
            target_mod, target_fn = found
            params = target_fn.args.posonlyargs + target_fn.args.args
            if [a.arg for a in params[:1]] in (["self"], ["cls"]):
                params = params[1:]
            by_name = {a.arg: a for a in params + target_fn.args.kwonlyargs}
            passed = [(params[i], a) for i, a in enumerate(call.args) if i < len(params)]
            passed += [(by_name[kw.arg], kw.value) for kw in call.keywords if kw.arg in by_name]
            typed = []
            for arg, value in passed:
                t = _type(value, held)
                if t:
                    declared = _node_type(ast.unparse(arg.annotation), config_nodes()) if arg.annotation else None
                    typed.append((arg.arg, declared if declared and declared != "Any" else t))
            if typed:  # one entry per call site, however many of its arguments carry the config
                self.enter(module, target_mod, target_fn, typed)

    def enter(self, caller: str, module: str, fn: ast.FunctionDef, params: list[tuple[str, str]]) -> None:
        if module != caller:
            self.entries.append((caller, module, fn.name))
        self.follow(module, fn, params)


def _tally(entries: list[tuple[str, str, str]], start: str) -> dict:
    """The entries, the indices of those that go back up (from `start`'s layer on), per module, the layers."""
    layer = layers()
    ups, previous = [], layer[start]
    for i, (_, callee, _) in enumerate(entries):
        if layer[callee] > previous:
            ups.append(i)
        previous = layer[callee]
    per_module: dict[str, int] = {}
    for _, callee, _ in entries:
        per_module[callee] = per_module.get(callee, 0) + 1
    return {"entries": entries, "ups": ups, "modules": per_module, "layers": layer}


def count() -> dict:
    """The entries in depth-first call order, the indices of those that go back up, the layers."""
    flow = Flow()
    module = ENTRY[0]
    assert resolve(*ENTRY), ENTRY
    # the console script composes the config itself and hands it to train_job: start there
    job = resolve("fishrl.train", "train_job")
    assert job is not None
    flow.enter(module, job[0], job[1], [("cfg", "TrainConfig")])
    return _tally(flow.entries, module)


def trace(overrides: list[str]) -> dict:
    """The same counts from a run: a short `fishrl.train.train` under `sys.setprofile`, recording each
    call from one fishrl module into another that receives the config or one of its nodes (the very
    objects, by identity): method calls and callbacks included, a config's own methods (the node as
    `self`: it is read, not passed on) and branches not taken left out."""
    import dataclasses
    import sys
    import tempfile

    from fishrl.cli import load_config
    from fishrl.train import train

    _, cfg = load_config("train", overrides)
    nodes: set[int] = set()

    def collect(obj) -> None:
        if dataclasses.is_dataclass(obj) and id(obj) not in nodes:
            nodes.add(id(obj))
            for f in dataclasses.fields(obj):
                collect(getattr(obj, f.name))

    collect(cfg)
    root = str(PACKAGE.parent) + "/"

    def module_of(filename: str) -> str | None:
        if not filename.startswith(str(PACKAGE)):
            return None
        return ".".join(Path(filename[len(root) :]).with_suffix("").parts).removesuffix(".__init__")

    sites: dict[tuple[str, int, str, str], None] = {}

    def profile(frame, event, _arg) -> None:
        if event != "call":
            return
        code, back = frame.f_code, frame.f_back
        callee = module_of(code.co_filename)
        caller = module_of(back.f_code.co_filename) if back else None
        if not callee or not caller or callee == caller:
            return
        names = [n for n in code.co_varnames[: code.co_argcount + code.co_kwonlyargcount] if n != "self"]
        if any(id(frame.f_locals.get(n)) in nodes for n in names):
            sites.setdefault((caller, back.f_lineno, callee, code.co_qualname), None)

    with tempfile.TemporaryDirectory() as run_dir:
        sys.setprofile(profile)
        try:
            train(cfg, run_dir)
        finally:
            sys.setprofile(None)
    return _tally([(caller, callee, name) for caller, _, callee, name in sites], "fishrl.train")


def main() -> None:
    global PACKAGE, LEAVES
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quiet", action="store_true", help="the counts only")
    parser.add_argument("--package", type=Path, default=PACKAGE, help="the fishrl/ folder to read")
    parser.add_argument("--leaves", action="store_true", help="count calls that pass a value read from the config")
    parser.add_argument("--run", nargs="*", metavar="OVERRIDE", help="count from a run (e.g. experiment=debug)")
    args = parser.parse_args()
    LEAVES = args.leaves
    quiet = args.quiet
    PACKAGE = args.package.resolve()
    if not (PACKAGE / "cli.py").is_file():
        parser.error(f"--package {args.package}: not a fishrl/ package folder (no cli.py in it)")
    got = trace(args.run) if args.run is not None else count()
    print(
        f"{len(got['entries'])} module entries into {len(got['modules'])} modules, "
        f"{len(got['ups'])} calls back up to a higher layer ({max(got['layers'].values()) + 1} layers)"
    )
    if not quiet:
        for i, (caller, callee, name) in enumerate(got["entries"]):
            mark = "  ^" if i in got["ups"] else ""
            print(f"  {caller} -> {callee}.{name} (layer {got['layers'][callee]}){mark}")


if __name__ == "__main__":
    main()
