"""The test procedures of docs/model.md section 6 and the figures they report.

Each procedure is one module of this package, registered in :data:`PROCEDURES`
(:mod:`simcore.procedures.base`); importing the package imports every module in it, so a new
test is a new module here (and its tests). Each procedure returns a dict with the keys of the
command line's JSON (the README) and keeps the :class:`SimResult` it came from under ``result``
for callers that want the time series.
"""

from __future__ import annotations

import importlib
import pkgutil

from .base import (
    ALL,
    COMPOSITE,
    CYCLE,
    ENERGY,
    PERFORMANCE,
    PROCEDURES,
    Figure,
    Procedure,
    all_figures,
    combined_of,
    energy_cycle,
    energy_figures,
    figure_of,
    metric_keys,
    names,
    parts_of,
    procedures,
    refusal,
    run_test,
)

for _module in pkgutil.iter_modules(__path__):
    if _module.name != "base":
        importlib.import_module(f"{__name__}.{_module.name}")

from .braking import braking  # noqa: E402  (the shipped procedures' functions, by name)
from .fifty_seventy import fifty_seventy  # noqa: E402
from .ivm60 import ivm60  # noqa: E402
from .range import range_test  # noqa: E402

PERFORMANCE_TESTS = names(PERFORMANCE)  # ivm60, 0-100, 50-70, braking
ENERGY_TESTS = names(ENERGY)  # udds, hwfet, us06, wltc3b
TESTS = PROCEDURES.names()

__all__ = [
    "ALL",
    "COMPOSITE",
    "CYCLE",
    "ENERGY",
    "ENERGY_TESTS",
    "PERFORMANCE",
    "PERFORMANCE_TESTS",
    "PROCEDURES",
    "TESTS",
    "Figure",
    "Procedure",
    "all_figures",
    "combined_of",
    "braking",
    "energy_cycle",
    "energy_figures",
    "fifty_seventy",
    "figure_of",
    "ivm60",
    "metric_keys",
    "names",
    "parts_of",
    "procedures",
    "range_test",
    "refusal",
    "run_test",
]
