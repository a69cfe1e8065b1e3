"""IVM to 60 mph: full pedal from standstill, timed from the first foot of motion."""

from __future__ import annotations

from ..breakdown import active_limits
from ..units import FOOT_M, MPH_TO_MPS
from .base import (
    LAUNCH_S,
    LOWER,
    PERFORMANCE,
    PROCEDURES,
    Figure,
    Procedure,
    crossing_time,
    launch,
)


def ivm60(vehicle, strategy: str, regen: bool) -> dict:
    """Full pedal from standstill: the reference steps 0 -> 90 mph at t = 20 s.

    IVM is the instant the vehicle has moved 1 ft; IVM-60 = t(60 mph) - t(IVM).
    """
    target = 60 * MPH_TO_MPS
    res = launch(vehicle, strategy, regen, target, "ivm60")
    t_ivm = crossing_time(res.time_s, res.distance_m, FOOT_M, after=LAUNCH_S)
    t_60 = crossing_time(res.time_s, res.speed_mps, target, after=LAUNCH_S)
    return {
        "ivm60_s": t_60 - t_ivm,
        "active_limits": active_limits(res, LAUNCH_S),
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
