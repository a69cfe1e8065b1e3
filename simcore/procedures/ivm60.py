"""IVM to 60 mph: full pedal from standstill."""

from __future__ import annotations

from ..breakdown import active_limits
from ..cycles import trace_from_points
from ..simulate import simulate
from ..strategies import make_strategy
from ..units import FOOT_M, MPH_TO_MPS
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

LAUNCH_S = 20.0  # the reference steps 0 -> 90 mph here


def ivm60(vehicle, strategy: str, regen: bool) -> dict:
    """Full pedal from standstill: the reference steps 0 -> 90 mph at t = 20 s.

    IVM is the instant the vehicle has moved 1 ft; IVM-60 = t(60 mph) - t(IVM).
    """
    step = LAUNCH_S
    t = grid((0.0, step, CRUISE_STEP_S), (step, step + 40.0, EVENT_STEP_S))
    cycle = trace_from_points("ivm60", [(step, 0.0), (step + STEP_EDGE_S, 90 * MPH_TO_MPS)], t)
    target = 60 * MPH_TO_MPS
    res = simulate(vehicle, cycle, make_strategy(strategy), regen, stop=lambda k, v, x: v >= target)
    t_ivm = crossing_time(res.time_s, res.distance_m, FOOT_M, after=step)
    t_60 = crossing_time(res.time_s, res.speed_mps, target, after=step)
    return {
        "ivm60_s": t_60 - t_ivm,
        "active_limits": active_limits(res, step),
        "result": res,
    }


@PROCEDURES.register
class Ivm60(Procedure):
    name = "ivm60"
    label = "IVM to 60 mph"
    description = "Full pedal from standstill; timed from the first foot of motion to 60 mph."
    kind = PERFORMANCE
    order = 10
    figures = (Figure("ivm60_s", "IVM to 60 mph", "s", 2, LOWER, headline=True),)

    def run(self, vehicle, strategy, regen, cycle=None):
        return ivm60(vehicle, strategy, regen)
