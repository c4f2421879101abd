"""Write docs/reference/config.md: every config field a user can override, generated from the schemas.

    python tools/config_reference.py            # (re)write the page
    python tools/config_reference.py --check    # exit 1 if the page is stale or a field lacks a description

Each field is listed under the dotted path a command line types (`agent.batch_size`), with its type,
the default the command composes with no overrides (the schema's own where the command's config
leaves the key out: a group option, such as task=waypoints, not chosen by default) and its
description: the docstring written under the field in `fishrl/config/*.py`. Polymorphic groups
(`task`, `eval`) list each option's fields. Hand-written instead of mkdocstrings' API pages because
those document classes, where a user needs the override path.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import sys
import textwrap
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PAGE = REPO / "docs" / "reference" / "config.md"


def field_docs(cls: type) -> dict[str, str]:
    """The docstrings written under a dataclass's fields (its bases' too), by field name."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(klass)))
        except (TypeError, OSError):
            continue
        body = tree.body[0].body
        for a, b in zip(body, body[1:]):
            if isinstance(a, ast.AnnAssign) and isinstance(b, ast.Expr) and isinstance(b.value, ast.Constant):
                docs[a.target.id] = " ".join(str(b.value.value).split())
    return docs


def nested(f: dataclasses.Field) -> type | None:
    """The dataclass a field holds by default (a group inside a group), or None for a leaf."""
    if f.default_factory is dataclasses.MISSING:
        return None
    value = f.default_factory()
    return type(value) if dataclasses.is_dataclass(value) else None


def leaves(cls: type, prefix: str) -> list[tuple[str, dataclasses.Field, str]]:
    """(dotted path, field, description) of every leaf under `cls`, depth first."""
    docs, out = field_docs(cls), []
    for f in dataclasses.fields(cls):
        sub = nested(f)
        if sub is not None:
            out += leaves(sub, f"{prefix}{f.name}.")
        else:
            out.append((f"{prefix}{f.name}", f, docs.get(f.name, "")))
    return out


def composed(name: str):
    """The command's config with no overrides, as plain containers."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    import fishrl.config  # noqa: F401  (registers the schemas)

    with initialize_config_dir(str(REPO / "conf"), version_base="1.3"):
        cfg = compose(name)
    return OmegaConf.to_container(cfg, resolve=False)


def default_of(path: str, f: dataclasses.Field, config) -> str:
    node = config
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            node = dataclasses.MISSING
            break
        node = node[key]
    if node is dataclasses.MISSING:
        node = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
    return "`" + str(node).replace("|", "\\|") + "`"


def sections() -> tuple[list[tuple[str, str, list[str]]], list[str]]:
    """(title, intro, table rows) per group of each command, and the paths without a description."""
    from fishrl.config import EvalConfig, TrainConfig
    from fishrl.config.design import DesignStudyConfig
    from fishrl.config.evaluate import SUITE_SCHEMAS
    from fishrl.config.simulate import SimulateConfig
    from fishrl.config.task import TASK_SCHEMAS

    out, undocumented = [], []
    for command, name, schema, polymorphic in (
        ("fishrl-train", "train", TrainConfig, {"task": TASK_SCHEMAS}),
        ("fishrl-eval", "evaluate", EvalConfig, {"eval": SUITE_SCHEMAS}),
        ("fishrl-simulate", "simulate", SimulateConfig, {"task": TASK_SCHEMAS}),
        ("fishrl-design", "design", DesignStudyConfig, {}),
    ):
        config, docs = composed(name), field_docs(schema)
        top = [f for f in dataclasses.fields(schema) if f.name not in polymorphic and nested(f) is None]
        out.append((f"{command}: top-level keys", "", [row(f.name, f, docs.get(f.name, ""), config) for f in top]))
        undocumented += [f"{command}: {f.name}" for f in top if not docs.get(f.name)]
        for f in dataclasses.fields(schema):
            groups = polymorphic.get(f.name) or ({"": nested(f)} if nested(f) else {})
            for option, cls in groups.items():
                chosen = (
                    not option
                    or (config.get(f.name) or {}).get("name", (config.get(f.name) or {}).get("suite")) == option
                )
                title = f"{command}: `{f.name}={option}`" if option else f"{command}: `{f.name}`"
                found = leaves(cls, f"{f.name}.")
                out.append((title, docs.get(f.name, ""), [row(p, g, d, config if chosen else {}) for p, g, d in found]))
                undocumented += [
                    f"{command}: {f.name}{'=' + option if option else ''}: {p}" for p, _, d in found if not d
                ]
    return out, sorted(set(undocumented))


def row(path: str, f: dataclasses.Field, doc: str, config) -> str:
    kind = str(f.type).replace("|", "&#124;")  # an escaped pipe inside a code span shows its backslash
    return f"| `{path}` | <code>{kind}</code> | {default_of(path, f, config)} | {doc.replace('|', chr(92) + '|')} |"


def page() -> tuple[str, list[str]]:
    parts, undocumented = sections()
    lines = [
        "<!-- generated by tools/config_reference.py from fishrl/config/*.py: edit the docstrings there, rerun it -->",
        "# Config reference",
        "",
        "Every key a command line can override, under the path it is typed as (`fishrl-train agent.batch_size=256`).",
        "The default is what the command composes with no overrides; a preset (`experiment=...`) or a group option",
        "(`agent=td3`, `task=line`) changes some of them: `fishrl-train experiment=hold --cfg job` prints a preset's.",
        "",
    ]
    for title, intro, table in parts:
        lines += [f"## {title}", ""]
        if intro:
            lines += [intro, ""]
        lines += ["| key | type | default | what it is |", "|---|---|---|---|", *table, ""]
    return "\n".join(lines), undocumented


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="fail on a stale page or an undocumented field")
    args = parser.parse_args()
    text, undocumented = page()
    if undocumented:
        print(
            "fields without a description (write a docstring under each):\n  " + "\n  ".join(undocumented),
            file=sys.stderr,
        )
    if args.check:
        stale = not PAGE.exists() or PAGE.read_text() != text
        if stale:
            print(f"{PAGE.relative_to(REPO)} is stale: run python tools/config_reference.py", file=sys.stderr)
        raise SystemExit(1 if stale or undocumented else 0)
    PAGE.parent.mkdir(parents=True, exist_ok=True)
    PAGE.write_text(text)
    print(f"wrote {PAGE.relative_to(REPO)}: {text.count(chr(10) + '| `')} keys")


if __name__ == "__main__":
    main()
