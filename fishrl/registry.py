"""A name -> thing table filled where each thing is defined (`@TASKS.add("yaw")` on the class), as
dm_control's `@SUITE.add` and BenchMARL's `associated_class()` do: a new task or suite is one
decorated definition, and every list of names (errors, `--help`, the checks) reads the table."""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from fishrl.errors import ConfigError

T = TypeVar("T")


class Registry(dict[str, T]):
    """`key` is the config key that picks an entry (`task.name`), `hint` how a user picks one;
    `stamp`, when given, is the attribute each registered class gets its name in (`YawTask.name`),
    so the name is written once, in the decorator."""

    def __init__(self, key: str, hint: str = "", stamp: str | None = None) -> None:
        super().__init__()
        self.key, self.hint, self.stamp = key, hint, stamp

    def add(self, name: str) -> Callable[[T], T]:
        def register(thing: T) -> T:
            if name in self:
                raise ValueError(f"{self.key} {name!r} is registered twice: {self[name]!r} and {thing!r}")
            if self.stamp:
                setattr(thing, self.stamp, name)
            self[name] = thing
            return thing

        return register

    def lookup(self, name: str) -> T:
        """The entry, or a ConfigError that names the key and the choices."""
        if name not in self:
            hint = f" ({self.hint})" if self.hint else ""
            raise ConfigError(f"{self.key} = {name!r} is unknown; choose one of {sorted(self)}{hint}.")
        return self[name]
