"""Plain mappings (Hydra groups) -> typed dataclasses, refusing unknown keys with a suggestion."""

from __future__ import annotations

import dataclasses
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
        if dataclasses.is_dataclass(hint) and isinstance(value, Mapping):
            value = build(hint, value, f"{group}.{key}")
        kwargs[key] = value
    try:
        return cls(**kwargs)
    except TypeError as err:  # pragma: no cover - unknown keys are caught above
        raise ConfigError(f"{group}: {err}") from err
