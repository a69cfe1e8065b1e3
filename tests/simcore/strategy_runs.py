"""Cached runs of the torque-distribution strategies shared by the strategy tests."""

from functools import cache
from pathlib import Path

from simcore import builtin_cycle, load_spec
from simcore.procedures import energy_figures
from simcore.simulate import simulate
from simcore.strategies import STRATEGIES, make_strategy
from simcore.strategies.global_optimum import run_global_optimum
from simcore.vehicle import Vehicle

VEHICLES_DIR = Path(__file__).resolve().parents[2] / "fixtures" / "vehicles"
ARCH1 = "arch1_efad_idm190_awd"
ALL_STRATEGIES = tuple(STRATEGIES)


@cache
def vehicle(name: str = ARCH1) -> Vehicle:
    return Vehicle(load_spec(VEHICLES_DIR / f"{name}.json"))


@cache
def run(strategy: str, cycle: str, regen: bool, name: str = ARCH1):
    """The SimResult of one strategy on a shipped cycle (GO through its whole-cycle plan)."""
    veh = vehicle(name)
    if strategy == "GO":
        return run_global_optimum(veh, builtin_cycle(cycle), regen)
    return simulate(veh, builtin_cycle(cycle), make_strategy(strategy), regen)


def energy_kwh_per_100mi(strategy: str, cycle: str, regen: bool, name: str = ARCH1) -> float:
    return energy_figures(run(strategy, cycle, regen, name))["energy_kwh_per_100mi"]
