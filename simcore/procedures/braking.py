"""60-0 mph braking: full brake from a 60 mph cruise."""

from __future__ import annotations

import numpy as np

from ..breakdown import active_limits
from ..cycles import trace_from_points
from ..simulate import simulate
from ..strategies import make_strategy
from ..units import MPH_TO_MPS
from ..vehicle import Vehicle
from .base import (
    CRUISE_STEP_S,
    EVENT_STEP_S,
    LOWER,
    PERFORMANCE,
    PROCEDURES,
    STEP_EDGE_S,
    Figure,
    Procedure,
    grid,
)


def braking(vehicle: Vehicle, strategy: str, regen: bool) -> dict:
    """Cruise at 60 mph, full brake at 40 s; distance from brake application to standstill."""
    step = 40.0
    t = grid((0.0, step, CRUISE_STEP_S), (step, step + 30.0, EVENT_STEP_S))
    cycle = trace_from_points("braking", [(step, 60 * MPH_TO_MPS), (step + STEP_EDGE_S, 0.0)], t)
    res = simulate(
        vehicle,
        cycle,
        make_strategy(strategy),
        regen,
        stop=lambda k, v, x: cycle.time_s[k] > step and v <= 0.0,
    )
    i0 = int(np.searchsorted(res.time_s, step))
    if res.speed_mps[-1] > 0.0:
        raise RuntimeError("the vehicle did not stop within the braking test")
    return {
        "braking_distance_m": float(res.distance_m[-1] - res.distance_m[i0]),
        "active_limits": active_limits(res, step),
        "result": res,
    }


@PROCEDURES.register
class Braking(Procedure):
    name = "braking"
    label = "60-0 mph braking"
    description = "Full brake from a 60 mph cruise; the distance from the brake step to standstill."
    kind = PERFORMANCE
    order = 40
    figures = (Figure("braking_distance_m", "60-0 mph braking", "m", 1, LOWER, headline=True),)

    def run(self, vehicle, strategy, regen, cycle=None):
        return braking(vehicle, strategy, regen)
