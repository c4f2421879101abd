"""Follow `cfg` through a short training run: which modules the config reaches, call by call.

    python tools/cfg_flow.py                          # a run of experiment=debug
    python tools/cfg_flow.py experiment=ablations/hold_pixels_fast ...   # any run's overrides

It trains `fishrl.train.train` under `sys.setprofile` and records each call from one fishrl module
into another that receives the config or one of its nodes (the very objects, by identity): method
calls and callbacks included, a config's own methods (the node as `self`: read, not passed on) and
branches not taken left out. It prints:
- the calls handed the whole `TrainConfig` (the rule: only the loop, the CLI and the preflight
  take it; every other part gets its groups or plain values);
- each **stop**, a call site in one module that hands a config node into another module;
- the **calls back up**: a stop into a higher layer than the module the previous stop went into
  (a module's layer is its longest import path down to a module that imports no other fishrl
  module, over every import in the file): the reader climbs back up the stack of layers.

A walk of the source rather than of a run cannot follow a registry's pick or `**groups`, so the run
is the measure.
"""

from __future__ import annotations

import argparse
import ast
import sys
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "fishrl"


@cache
def sources() -> dict[str, ast.Module]:
    out = {}
    for f in PACKAGE.rglob("*.py"):
        name = ".".join(f.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        out[name] = ast.parse(f.read_text())
    return out


def _imports(module: str) -> set[str]:
    """The fishrl modules `module` imports, anywhere in the file (`from fishrl.x import y`: x, or x.y
    when that is a module)."""
    mods, out = sources(), set()
    for node in ast.walk(mods[module]):
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("fishrl")):
            base = node.module or ""
            if node.level:  # relative import
                parts = module.split(".")[: -node.level] if module in mods else module.split(".")
                base = ".".join(parts + ([base] if base else []))
            out |= {f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("fishrl")}
    return {m for m in out if m in mods and m != module}


@cache
def layers() -> dict[str, int]:
    graph = {m: _imports(m) for m in sources()}

    @cache
    def layer(m: str) -> int:
        return 1 + max((layer(d) for d in graph[m]), default=-1)

    return {m: layer(m) for m in graph}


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


def trace(overrides: list[str]) -> dict:
    """The stops of a short run with `overrides` (the module docstring), the indices of the calls
    back up, and `whole`: the calls handed the `TrainConfig` itself, (caller, callee, function)."""
    import dataclasses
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
    whole: dict[tuple[str, str, str], None] = {}  # the calls handed the TrainConfig itself

    def profile(frame, event, _arg) -> None:
        if event != "call":
            return
        code, back = frame.f_code, frame.f_back
        callee = module_of(code.co_filename)
        caller = module_of(back.f_code.co_filename) if back else None
        if not callee or not caller or callee == caller:
            return
        names = [n for n in code.co_varnames[: code.co_argcount + code.co_kwonlyargcount] if n != "self"]
        passed = {id(frame.f_locals.get(n)) for n in names}
        if passed & nodes:
            sites.setdefault((caller, back.f_lineno, callee, code.co_qualname), None)
        if id(cfg) in passed:
            whole.setdefault((caller, callee, code.co_qualname), None)

    with tempfile.TemporaryDirectory() as run_dir:
        sys.setprofile(profile)
        try:
            train(cfg, run_dir)
        finally:
            sys.setprofile(None)
    got = _tally([(caller, callee, name) for caller, _, callee, name in sites], "fishrl.train")
    return {**got, "whole": list(whole)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "overrides", nargs="*", default=["experiment=debug"], help="the run's (default experiment=debug)"
    )
    parser.add_argument("--quiet", action="store_true", help="the counts only")
    args = parser.parse_args()
    from fishrl.errors import ConfigError

    try:
        got = trace([*args.overrides, "progress_bar=false"])
    except ConfigError as err:
        parser.error(str(err))
    print("the whole TrainConfig goes to: " + ", ".join(f"{callee}.{name}" for _, callee, name in got["whole"]))
    print(
        f"{len(got['entries'])} stops in {len(got['modules'])} modules, "
        f"{len(got['ups'])} calls back up to a higher layer ({max(got['layers'].values()) + 1} layers)"
    )
    if not args.quiet:
        for i, (caller, callee, name) in enumerate(got["entries"]):
            mark = "  ^" if i in got["ups"] else ""
            print(f"  {caller} -> {callee}.{name} (layer {got['layers'][callee]}){mark}")


if __name__ == "__main__":
    sys.path.insert(0, str(PACKAGE.parent))
    main()
