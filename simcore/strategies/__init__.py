"""Torque-distribution strategies: how the derated total axle torque is split front / rear.

Each strategy is one module of this package: a :class:`simcore.split.Strategy` subclass with its
name, label, description and order, registered in :data:`simcore.split.STRATEGIES`. Importing
the package imports every module in it, so a new strategy is a new module here (and its tests);
the spec's validation, the command line, the web app and the docs list it from the registry.
The contract between a strategy and the simulation is in :mod:`simcore.split`; the shipped
strategies are described in docs/model.md section 5.
"""

from __future__ import annotations

import importlib
import pkgutil

from ..split import STRATEGIES, AxleLimits, StepContext, Strategy, reallocate

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")


def make_strategy(name: str) -> Strategy:
    """A fresh strategy object by its spec name (FR, TA, ...)."""
    cls = STRATEGIES.get(name.upper())
    if cls is None:
        known = ", ".join(STRATEGIES)
        raise ValueError(f"strategy {name!r} is not available (available: {known})")
    return cls()


def causal_strategies() -> tuple[str, ...]:
    """The strategies a controller can run step by step (every test, not only energy cycles)."""
    return tuple(s.name for s in STRATEGIES.entries() if s.causal)


__all__ = [
    "STRATEGIES",
    "AxleLimits",
    "StepContext",
    "Strategy",
    "causal_strategies",
    "make_strategy",
    "reallocate",
]
