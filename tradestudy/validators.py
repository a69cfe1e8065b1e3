"""Checks on drive-cycle series, shared by the DriveCycle model and CSV loading.

The rules are those of the drive-cycle CSV contract (README, "Files"): strictly increasing time,
speed >= 0, finite numbers, one speed (and grade, if any) per time sample.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


class CycleSeriesError(ValueError):
    """A cycle series is invalid; ``field`` names the series (time_s, speed_mps, grade)."""

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


def _numbers(field: str, values: object) -> list[float]:
    if not isinstance(values, (list, tuple)) or not values:
        raise CycleSeriesError(field, "must be a non-empty list of numbers")
    out = []
    for i, value in enumerate(values):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CycleSeriesError(field, f"sample {i} is not a number ({value!r})")
        if not math.isfinite(value):
            raise CycleSeriesError(field, f"sample {i} is not finite")
        out.append(float(value))
    return out


def check_cycle_series(
    time_s: Sequence[float], speed_mps: Sequence[float], grade: Sequence[float] | None = None
) -> None:
    """Raise CycleSeriesError naming the series and the sample at fault."""
    times = _numbers("time_s", time_s)
    if len(times) < 2:
        raise CycleSeriesError("time_s", "needs at least two samples")
    for i in range(1, len(times)):
        if times[i] <= times[i - 1]:
            raise CycleSeriesError(
                "time_s",
                f"must be strictly increasing (sample {i}: {times[i]:g} after {times[i - 1]:g})",
            )
    speeds = _numbers("speed_mps", speed_mps)
    if len(speeds) != len(times):
        raise CycleSeriesError("speed_mps", f"has {len(speeds)} samples, time_s has {len(times)}")
    for i, speed in enumerate(speeds):
        if speed < 0:
            raise CycleSeriesError("speed_mps", f"must be >= 0 (sample {i}: {speed:g} m/s)")
    if grade is not None:
        grades = _numbers("grade", grade)
        if len(grades) != len(times):
            raise CycleSeriesError("grade", f"has {len(grades)} samples, time_s has {len(times)}")
        for i, value in enumerate(grades):
            if not -1 < value < 1:
                raise CycleSeriesError("grade", f"must be within (-1, 1) (sample {i}: {value:g})")
