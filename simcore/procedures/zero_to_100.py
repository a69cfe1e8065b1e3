"""0-100 km/h: full pedal from standstill, timed from the pedal step (the European figure)."""

from __future__ import annotations

from ..breakdown import active_limits
from ..cycles import trace_from_points
from ..simulate import simulate
from ..strategies import make_strategy
from ..units import KPH_TO_MPS, MPH_TO_MPS
from .base import (
    CRUISE_STEP_S,
    EVENT_STEP_S,
    LOWER,
    PERFORMANCE,
    PROCEDURES,
    STEP_EDGE_S,
    Figure,
    Procedure,
    crossing_time,
    grid,
)

LAUNCH_S = 20.0  # the reference steps 0 -> 90 mph here, as in IVM-60


@PROCEDURES.register
class ZeroTo100(Procedure):
    name = "0-100"
    label = "0-100 km/h"
    description = "Full pedal from standstill; timed from the pedal step to 100 km/h (no rollout)."
    kind = PERFORMANCE
    order = 20
    figures = (Figure("t0_100_kmh_s", "0-100 km/h", "s", 2, LOWER, headline=True),)

    def run(self, vehicle, strategy, regen, cycle=None):
        step = LAUNCH_S
        t = grid((0.0, step, CRUISE_STEP_S), (step, step + 40.0, EVENT_STEP_S))
        trace = [(step, 0.0), (step + STEP_EDGE_S, 90 * MPH_TO_MPS)]
        target = 100 * KPH_TO_MPS
        res = simulate(
            vehicle,
            trace_from_points("0-100", trace, t),
            make_strategy(strategy),
            regen,
            stop=lambda k, v, x: v >= target,
        )
        return {
            "t0_100_kmh_s": crossing_time(res.time_s, res.speed_mps, target, after=step) - step,
            "active_limits": active_limits(res, step),
            "result": res,
        }
