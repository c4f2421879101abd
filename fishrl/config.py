"""Plain mappings (Hydra groups) -> typed dataclasses: unknown keys and wrong types are refused with
a message that names the key, the bad value and what is allowed."""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from typing import Any, TypeVar

from omegaconf import DictConfig, OmegaConf

from fishrl.errors import ConfigError, unknown_key_message

T = TypeVar("T")


def to_plain(cfg: Any) -> Any:
    """A resolved plain-Python copy of an OmegaConf node (or the value itself)."""
    if isinstance(cfg, DictConfig) or OmegaConf.is_config(cfg):
        return OmegaConf.to_container(cfg, resolve=True)
    return cfg


def _type_ok(value: Any, hint: Any) -> tuple[bool, str]:
    """Does `value` fit the annotation `hint`? Returns (ok, description of what is allowed)."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        options = typing.get_args(hint)
        results = [_type_ok(value, h) for h in options]
        return any(ok for ok, _ in results), " or ".join(d for _, d in results)
    if hint is type(None):
        return value is None, "null"
    if hint is bool:
        return isinstance(value, bool), "true/false"
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool), "an integer"
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool), "a number"
    if hint is str:
        return isinstance(value, str), "a string"
    if origin is list:
        (item,) = typing.get_args(hint) or (Any,)
        if not isinstance(value, (list, tuple)):
            return False, f"a list of {_describe(item)}"
        return all(_type_ok(v, item)[0] for v in value), f"a list of {_describe(item)}"
    if origin is dict or hint is dict:
        return isinstance(value, Mapping), "a mapping"
    return True, "anything"


def _describe(hint: Any) -> str:
    return _type_ok(object(), hint)[1] if hint is not Any else "values"


def build(cls: type[T], data: Mapping[str, Any] | None, group: str, ignore: tuple[str, ...] = ()) -> T:
    """Instantiate dataclass `cls` from `data`; nested dataclass fields are built recursively."""
    data = dict(to_plain(data) or {})
    for key in ignore:
        data.pop(key, None)
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    kwargs = {}
    for key, value in data.items():
        if key not in names:
            raise ConfigError(unknown_key_message(group, key, names))
        hint = hints.get(key)
        if dataclasses.is_dataclass(hint):
            if not isinstance(value, Mapping):
                raise ConfigError(f"{group}.{key} = {value!r} must be a mapping of {hint.__name__} fields.")
            value = build(hint, value, f"{group}.{key}")
        elif hint is not None:
            ok, allowed = _type_ok(value, hint)
            if not ok:
                raise ConfigError(f"{group}.{key} = {value!r} ({type(value).__name__}) must be {allowed}.")
            if hint is float and isinstance(value, int):
                value = float(value)
        kwargs[key] = value
    return cls(**kwargs)
