"""The energy tests: one charge-depleting run of each shipped regulatory cycle."""

from __future__ import annotations

from ..cycles import BUILTIN_CYCLES, builtin_cycle
from .base import (
    ENERGY,
    HIGHER,
    LOWER,
    PROCEDURES,
    TRACKING_FIGURES,
    Figure,
    Procedure,
    energy_cycle,
)

LABELS = {"udds": "UDDS", "hwfet": "HWFET", "us06": "US06", "wltc3b": "WLTC 3b"}
DESCRIPTIONS = {
    "udds": "EPA urban dynamometer driving schedule (city), 1369 s.",
    "hwfet": "EPA highway fuel economy test, 765 s.",
    "us06": "EPA high-speed, high-acceleration supplemental cycle, 600 s.",
    "wltc3b": "WLTC class 3b, the worldwide harmonised light-vehicle cycle, 1800 s.",
}


class EnergyCycle(Procedure):
    """Net DC battery energy per distance over a shipped cycle, and what it is made of."""

    kind = ENERGY

    def __init__(self, name: str, order: int):
        self.name = name
        self.label = LABELS.get(name, name.upper())
        self.description = DESCRIPTIONS.get(name, "")
        self.order = order
        self.figures = (
            Figure("energy_kwh_per_100mi", f"{self.label} energy", "kWh/100 mi", 1, LOWER, True),
            Figure("mpge", self.label, "MPGe", 0, HIGHER, headline=True),
            Figure("distance_mi", f"{self.label} distance", "mi", 2),
            Figure("range_mi", f"{self.label} range", "mi", 0, HIGHER),
            *TRACKING_FIGURES,
            Figure("penalised_cost_kj", "penalised cost", "kJ", 0, LOWER),
            Figure("unit_switches", "unit switches", "", 0, LOWER),
        )

    def run(self, vehicle, strategy, regen, cycle=None):
        return energy_cycle(vehicle, strategy, regen, cycle or builtin_cycle(self.name))


for _order, _name in enumerate(BUILTIN_CYCLES, start=50):
    PROCEDURES.register(EnergyCycle(_name, _order))
