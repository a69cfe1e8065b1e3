"""The drive-cycle library: the shipped cycles' rows, and the values of a row from a CSV or a
simcore cycle."""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

from evstudy.sync import sync_row
from simcore.cycles import BUILTIN_CYCLES, Cycle, builtin_cycle, load_cycle_csv
from simcore.procedures import PROCEDURES
from tradestudy.choices import CycleSource
from tradestudy.models import (
    DriveCycle,
)

CYCLE_NAMES = {filename: name for name, filename in BUILTIN_CYCLES.items()}


def cycle_values_from_csv(path: str | Path) -> dict[str, Any]:
    """Time, speed and grade series of a cycle CSV, read by simcore (CycleError names the line)."""
    return cycle_values(load_cycle_csv(path))


def cycle_values(cycle: Cycle) -> dict[str, Any]:
    """A DriveCycle's time, speed and grade series from a simcore cycle."""
    grade = cycle.grade.tolist()
    return {
        "time_s": cycle.time_s.tolist(),
        "speed_mps": cycle.speed_mps.tolist(),
        # A cycle without a grade column comes back as zeros; store that as "no grade".
        "grade": grade if any(g != 0 for g in grade) else None,
    }


def load_builtin_cycle(path: str | Path) -> tuple[DriveCycle, bool, bool]:
    """Create or update a shipped cycle from its CSV; named as simcore names it (udds...)."""
    path = Path(path)
    name = CYCLE_NAMES.get(path.name, path.stem)
    values = cycle_values_from_csv(path)
    values["source"] = CycleSource.BUILTIN
    values["description"] = f"shipped with the project ({path.name})"
    return sync_row(DriveCycle, {"name": name}, values)


@cache
def _shipped_values(name: str) -> dict[str, Any]:
    return cycle_values(builtin_cycle(name))


def shipped_test(cycle: DriveCycle) -> str | None:
    """The shipped test that simulates this library cycle's trace (``udds`` for the library's
    UDDS), or None: a built-in row of the shared library whose samples are still the shipped
    file's, so that a run of the test is a run on this cycle."""
    name = cycle.name
    if cycle.source != CycleSource.BUILTIN or cycle.project_id is not None:
        return None
    if name not in BUILTIN_CYCLES or name not in PROCEDURES:
        return None
    shipped = _shipped_values(name)
    same = (
        list(cycle.time_s) == shipped["time_s"]
        and list(cycle.speed_mps) == shipped["speed_mps"]
        and (cycle.grade or None) == shipped["grade"]
    )
    return name if same else None
