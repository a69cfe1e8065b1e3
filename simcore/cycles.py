"""Drive cycles: the shipped regulatory traces, CSV files, and the traces of the test procedures.

CSV: header ``time_s`` and one of ``speed_mps``, ``speed_kph``, ``speed_mph``; an optional
``grade`` column (rise/run). Time strictly increasing, speed >= 0, no gaps or NaN. A rejected file
names the line at fault.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import CycleError
from .units import KPH_TO_MPS, MPH_TO_MPS

CYCLES_DIR = Path(__file__).resolve().parent.parent / "fixtures" / "cycles"
BUILTIN_CYCLES = {
    "udds": "udds.csv",
    "hwfet": "hwfet.csv",
    "us06": "us06.csv",
    "wltc3b": "wltc_3b.csv",
}
SPEED_COLUMNS = {"speed_mps": 1.0, "speed_kph": KPH_TO_MPS, "speed_mph": MPH_TO_MPS}


@dataclass(frozen=True)
class Cycle:
    """A speed trace: time (s), reference speed (m/s) and grade (rise/run) at each sample."""

    name: str
    time_s: np.ndarray
    speed_mps: np.ndarray
    grade: np.ndarray

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    @property
    def distance_m(self) -> float:
        """Distance of the reference trace (trapezoidal)."""
        v, t = self.speed_mps, self.time_s
        return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)))


def parse_cycle_csv(text: str, name: str = "cycle", source: str = "") -> Cycle:
    """Parse and validate cycle CSV text."""
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise CycleError("empty file", 0, source) from None
    if "time_s" not in header:
        raise CycleError("header must have a time_s column", 1, source)
    speed_cols = [c for c in header if c in SPEED_COLUMNS]
    if len(speed_cols) != 1:
        raise CycleError(
            "header must have exactly one of speed_mps, speed_kph, speed_mph", 1, source
        )
    unknown = [c for c in header if c not in ("time_s", "grade", *SPEED_COLUMNS)]
    if unknown:
        raise CycleError(f"unknown column {unknown[0]!r}", 1, source)
    i_t, i_v = header.index("time_s"), header.index(speed_cols[0])
    i_g = header.index("grade") if "grade" in header else None
    scale = SPEED_COLUMNS[speed_cols[0]]
    times, speeds, grades = [], [], []
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            raise CycleError("empty line (gaps are not allowed)", line_no, source)
        if len(row) != len(header):
            raise CycleError(f"expected {len(header)} values, got {len(row)}", line_no, source)
        values = []
        for col, idx in (("time_s", i_t), (speed_cols[0], i_v), ("grade", i_g)):
            if idx is None:
                values.append(0.0)
                continue
            try:
                val = float(row[idx])
            except ValueError:
                raise CycleError(f"{col} is not a number ({row[idx]!r})", line_no, source) from None
            if not math.isfinite(val):
                raise CycleError(f"{col} is not finite ({row[idx]!r})", line_no, source)
            values.append(val)
        t, v, g = values
        if times and t <= times[-1]:
            raise CycleError(
                f"time_s must increase strictly ({t:g} after {times[-1]:g})", line_no, source
            )
        if v < 0:
            raise CycleError(f"{speed_cols[0]} must be >= 0 (got {v:g})", line_no, source)
        if not -1.0 < g < 1.0:
            raise CycleError(f"grade must lie within (-1, 1) (got {g:g})", line_no, source)
        times.append(t)
        speeds.append(v * scale)
        grades.append(g)
    if len(times) < 2:
        raise CycleError("a cycle needs at least two samples", 0, source)
    return Cycle(name, np.asarray(times), np.asarray(speeds), np.asarray(grades))


def load_cycle_csv(path: str | Path, name: str | None = None) -> Cycle:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CycleError("no such file", 0, str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CycleError(f"cannot read ({exc.__class__.__name__})", 0, str(path)) from None
    return parse_cycle_csv(text, name or path.stem, str(path))


def builtin_cycle(name: str) -> Cycle:
    """One of the shipped cycles: udds, hwfet, us06, wltc3b."""
    return load_cycle_csv(CYCLES_DIR / BUILTIN_CYCLES[name], name)


def trace_from_points(name: str, points: list[tuple[float, float]], time_s: np.ndarray) -> Cycle:
    """A procedure's reference trace: speed linear between (time s, speed m/s) breakpoints,
    sampled at ``time_s`` (which may be finer where the procedure needs it)."""
    t_pts, v_pts = zip(*points)
    time_s = np.asarray(time_s, float)
    return Cycle(name, time_s, np.interp(time_s, t_pts, v_pts), np.zeros(time_s.size))
