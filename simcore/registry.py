"""Registries: the one list of each kind of plug-in (strategies, test procedures).

A plug-in is a class with a ``name`` (what specs, the command line and the database store), a
``label`` and an ``order`` (where it is listed). Its module registers it with
:meth:`Registry.register`; the packages :mod:`simcore.strategies` and :mod:`simcore.procedures`
import every module they hold, so adding a plug-in is adding one module. Everything that lists
the names (spec validation, the command line, the web app's choices, its API enums, its pages
and the docs tables) reads them from here.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any


class Registry:
    """Named plug-ins of one kind, listed by their ``order``; iterating gives the names."""

    def __init__(self, kind: str, instances: bool = False):
        self.kind = kind
        self.instances = instances  # keep one instance of a registered class, not the class
        self._items: dict[str, Any] = {}

    def register(self, item):
        """Add a plug-in (a class, or an instance); usable as a class decorator."""
        name = item.name
        if not name or name in self._items:
            raise ValueError(f"{self.kind} {name!r} is registered twice or has no name")
        self._items[name] = item() if self.instances and isinstance(item, type) else item
        return item

    def __getitem__(self, name: str):
        return self._items[name]

    def get(self, name: str, default=None):
        return self._items.get(name, default)

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._items)

    def __bool__(self) -> bool:  # a registry is a list of choices even while it fills
        return True

    def entries(self) -> list:
        """The plug-ins, in their order."""
        return sorted(self._items.values(), key=lambda item: (item.order, item.name))

    def names(self) -> tuple[str, ...]:
        return tuple(item.name for item in self.entries())

    def choices(self) -> list[tuple[str, str]]:
        """(name, label) pairs, in order: the choices of a form or an API field."""
        return [(item.name, item.label) for item in self.entries()]

    def unknown(self, name: object) -> str:
        """The message for a name that is not registered."""
        return f"unknown {self.kind} {name!r} (one of {', '.join(self.names())})"
