"""Typed configs from composed ones (`typed`, `from_mapping`), and OmegaConf's errors in our words (`explain`)."""

from __future__ import annotations

import dataclasses
import re
from typing import Any

from omegaconf import DictConfig, OmegaConf

from fishrl.errors import ConfigError, unknown_key_message

SCHEMAS: dict[str, type] = {}
"""Every schema dataclass by name (filled by fishrl.config on import): the did-you-mean of `explain`."""
_TYPE_WORDS = {"Float": "a number", "Integer": "an integer", "String": "a string"}


def _fields(cls: type) -> set[str]:
    return {f.name for f in dataclasses.fields(cls)}


def check_keys(node: Any, path: str, app: str) -> None:
    """Refuse keys that a node's schema does not have (`+key=value` adds them past Hydra's check)."""
    if isinstance(node, DictConfig):
        cls = OmegaConf.get_type(node)
        known = _fields(cls) if dataclasses.is_dataclass(cls) else None
        for key in node.keys():
            if key == "hydra" and not path:
                continue
            if known is not None and key not in known:
                raise ConfigError(unknown_key_message(path or app, str(key), known))
            if known is not None:  # untyped mappings (eval.task) are checked where they are built
                name = str(key)
                check_keys(node._get_node(key), f"{path}.{name}" if path else name, app)


def typed(cfg: DictConfig, app: str, prefix: str = "") -> Any:
    """The composed config as typed objects, every check run; ConfigError if not."""
    check_keys(cfg, prefix, app)
    plain = cfg.copy()
    with_flag = OmegaConf.is_struct(plain)
    OmegaConf.set_struct(plain, False)
    plain.pop("hydra", None)
    OmegaConf.set_struct(plain, with_flag)
    try:
        return OmegaConf.to_object(plain)
    except ConfigError:
        raise
    except Exception as err:  # noqa: BLE001 - OmegaConf's errors, said in our words
        raise explain(err, app, prefix) from err


def explain(err: BaseException, app: str, prefix: str = "") -> ConfigError:
    """Hydra's and OmegaConf's config errors as one message that names the key and the fix
    (`prefix`: the group a node was built for, when its keys are relative to it)."""
    cause = err.__cause__ or err
    text = str(cause)

    def _full_key(text: str) -> str:
        m = re.search(r"full_key: (\S+)", text)
        key = m.group(1) if m else "?"
        return f"{prefix}.{key}" if prefix else key

    m = re.search(r"Key '([^']+)' not in '(\w+)'", text)
    if m:
        key, owner = m.groups()
        parent = _full_key(text).rpartition(".")[0]
        schemas = SCHEMAS
        valid = _fields(schemas[owner]) if owner in schemas else set()
        return ConfigError(unknown_key_message(parent or app, key, valid))
    m = re.search(r"Value '(.*)' of type '(\w+)' could not be converted to (\w+)", text)
    if m:
        value, vtype, want = m.groups()
        return ConfigError(f"{_full_key(text)} = {value!r} ({vtype}) must be {_TYPE_WORDS.get(want, want)}.")
    m = re.search(r"Value '(.*)' is not a valid bool", text)
    if m:
        return ConfigError(f"{_full_key(text)} = {m.group(1)!r} must be true or false.")
    m = re.search(r"Could not find '([^']+)'", text)
    if m:
        group, _, option = m.group(1).rpartition("/")
        options = re.findall(r"^\t(\S+)$", text, re.M)
        hint = f"; choose one of {', '.join(options)}" if options else ""
        return ConfigError(f"{group}={option}: there is no conf/{group}/{option}.yaml{hint}.")
    if "Missing mandatory value" in text:
        return ConfigError(f"{_full_key(text)} must be given (it has no default), e.g. {_full_key(text)}=<value>.")
    first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
    if type(err).__name__ == "OverrideParseException":
        return ConfigError(
            f"{app}: cannot parse the command line ({first}). A value with '=', ',', spaces or brackets must "
            "be quoted for Hydra, e.g. 'policy=\"outputs/train/a=b/checkpoints/policy.pt\"'."
        )
    return ConfigError(f"{app}: {first}")


def from_mapping(cls: type, data: Any, group: str) -> Any:
    """A typed `cls` from a plain mapping (or a DictConfig), checked as a composed config is."""
    node = OmegaConf.structured(cls)
    try:
        node = OmegaConf.merge(node, data or {})
    except Exception as err:  # noqa: BLE001 - OmegaConf's errors, said in our words
        raise explain(err, group, prefix=group) from err
    assert isinstance(node, DictConfig)  # a structured dataclass merged with a mapping
    return typed(node, group, prefix=group)
