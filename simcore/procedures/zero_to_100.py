"""0-100 km/h: full pedal from standstill, timed from the pedal step (the European figure)."""

from __future__ import annotations

from ..breakdown import active_limits
from ..units import KPH_TO_MPS
from .base import LAUNCH_S, LOWER, PERFORMANCE, PROCEDURES, Figure, Procedure, crossing_time, launch


@PROCEDURES.register
class ZeroTo100(Procedure):
    name = "0-100"
    label = "0-100 km/h"
    description = "Full pedal from standstill; timed from the pedal step to 100 km/h (no rollout)."
    kind = PERFORMANCE
    order = 20
    figures = (Figure("t0_100_kmh_s", "0-100 km/h", "s", 2, LOWER, headline=True),)

    def run(self, vehicle, strategy, regen, cycle=None):
        target = 100 * KPH_TO_MPS
        res = launch(vehicle, strategy, regen, target, "0-100")
        return {
            "t0_100_kmh_s": crossing_time(res.time_s, res.speed_mps, target, after=LAUNCH_S)
            - LAUNCH_S,
            "active_limits": active_limits(res, LAUNCH_S),
            "result": res,
        }
