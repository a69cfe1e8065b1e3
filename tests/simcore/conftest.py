"""Shared fixtures for the simulation-core tests: the reference vehicles and cached runs."""

from functools import cache
from pathlib import Path

import pytest

from simcore import builtin_cycle, load_spec, simulate
from simcore.strategies import make_strategy
from simcore.vehicle import Vehicle

VEHICLES_DIR = Path(__file__).resolve().parents[2] / "fixtures" / "vehicles"
REFERENCE_VEHICLES = sorted(p.stem for p in VEHICLES_DIR.glob("*.json"))


@cache
def reference_spec(name: str):
    return load_spec(VEHICLES_DIR / f"{name}.json")


@cache
def cycle_run(name: str, cycle: str, strategy: str, regen: bool):
    """One simulation of a reference vehicle over a shipped cycle, computed once per session."""
    return simulate(
        Vehicle(reference_spec(name)), builtin_cycle(cycle), make_strategy(strategy), regen
    )


@pytest.fixture(params=REFERENCE_VEHICLES)
def vehicle_name(request):
    return request.param
