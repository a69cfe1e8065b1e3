"""50-70 mph: full pedal from a 50 mph cruise."""

from __future__ import annotations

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
    TRACKING_FIGURES,
    Figure,
    Procedure,
    crossing_time,
    grid,
    tracking,
)


def fifty_seventy(vehicle: Vehicle, strategy: str, regen: bool) -> dict:
    """Cruise at 60 mph, slow to 50 mph at 40 s, cruise, full pedal at 80 s towards 90 mph;
    report t(70 mph) - t(50 mph) after the pedal step."""
    v60, v50, v70 = 60 * MPH_TO_MPS, 50 * MPH_TO_MPS, 70 * MPH_TO_MPS
    slow_end = 40.0 + (v60 - v50) / 1.0  # a gentle 1 m/s^2 slow-down
    step = 80.0
    t = grid((0.0, step, CRUISE_STEP_S), (step, step + 40.0, EVENT_STEP_S))
    pts = [
        (0.0, v60),
        (40.0, v60),
        (slow_end, v50),
        (step, v50),
        (step + STEP_EDGE_S, 90 * MPH_TO_MPS),
    ]
    cycle = trace_from_points("50-70", pts, t)
    res = simulate(
        vehicle,
        cycle,
        make_strategy(strategy),
        regen,
        stop=lambda k, v, x: cycle.time_s[k] > step and v >= v70,
    )
    t_50 = crossing_time(res.time_s, res.speed_mps, v50 - 1e-9, after=step)
    t_70 = crossing_time(res.time_s, res.speed_mps, v70, after=step)
    return {
        "t50_70_s": t_70 - t_50,
        "active_limits": active_limits(res, step),
        "result": res,
        **tracking(res, end_s=step),
    }


@PROCEDURES.register
class FiftySeventy(Procedure):
    name = "50-70"
    label = "50-70 mph"
    description = "Full pedal from a 50 mph cruise; timed from the pedal step to 70 mph."
    kind = PERFORMANCE
    order = 30
    figures = (
        Figure("t50_70_s", "50-70 mph", "s", 2, LOWER, headline=True),
        *TRACKING_FIGURES,
    )

    def run(self, vehicle, strategy, regen, cycle=None):
        return fifty_seventy(vehicle, strategy, regen)
