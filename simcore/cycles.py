"""Drive cycles: the shipped regulatory traces, CSV files, and the traces of the test procedures.

CSV: header ``time_s`` and one of ``speed_mps``, ``speed_kph``, ``speed_mph``; an optional
``grade`` column (rise/run). Time strictly increasing, speed >= 0, no gaps or NaN. A rejected file
names the line at fault.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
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


def read_csv_header(text: str, source: str = "", error: type[CycleError] = CycleError):
    """Open time-series CSV text: its stripped header and a reader positioned on line 2.

    Shared by drive cycles and logged drives (:mod:`simcore.logdata`), so that both name the
    line at fault the same way; ``error`` is the exception class raised.
    """
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise error("empty file", 0, source) from None
    return header, reader


def read_csv_rows(
    reader,
    header: list[str],
    columns: list[str],
    source: str = "",
    check_row: Callable[[dict[str, float], int], None] | None = None,
    error: type[CycleError] = CycleError,
) -> dict[str, np.ndarray]:
    """Read the data lines of a time-series CSV into one float array per column.

    ``columns`` are the header columns to read, in the order their values are checked (so the
    first bad value named is the first in that order). Every line must be complete, every value
    a finite number, and ``time_s`` strictly increasing; ``check_row(values, line_no)`` then
    applies the caller's own range checks and raises ``error`` naming the line.
    """
    index = {col: header.index(col) for col in columns}
    out: dict[str, list[float]] = {col: [] for col in columns}
    times = out.get("time_s")
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            raise error("empty line (gaps are not allowed)", line_no, source)
        if len(row) != len(header):
            raise error(f"expected {len(header)} values, got {len(row)}", line_no, source)
        values = {}
        for col in columns:
            text = row[index[col]]
            try:
                val = float(text)
            except ValueError:
                raise error(f"{col} is not a number ({text!r})", line_no, source) from None
            if not math.isfinite(val):
                raise error(f"{col} is not finite ({text!r})", line_no, source)
            values[col] = val
        if times is not None and times and values["time_s"] <= times[-1]:
            raise error(
                f"time_s must increase strictly ({values['time_s']:g} after {times[-1]:g})",
                line_no,
                source,
            )
        if check_row is not None:
            check_row(values, line_no)
        for col in columns:
            out[col].append(values[col])
    return {col: np.asarray(vals, float) for col, vals in out.items()}


def parse_cycle_csv(text: str, name: str = "cycle", source: str = "") -> Cycle:
    """Parse and validate cycle CSV text."""
    header, reader = read_csv_header(text, source)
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
    speed_col = speed_cols[0]
    columns = ["time_s", speed_col, *(["grade"] if "grade" in header else [])]

    def check(values: dict[str, float], line_no: int) -> None:
        if values[speed_col] < 0:
            raise CycleError(
                f"{speed_col} must be >= 0 (got {values[speed_col]:g})", line_no, source
            )
        g = values.get("grade", 0.0)
        if not -1.0 < g < 1.0:
            raise CycleError(f"grade must lie within (-1, 1) (got {g:g})", line_no, source)

    data = read_csv_rows(reader, header, columns, source, check)
    times = data["time_s"]
    if times.size < 2:
        raise CycleError("a cycle needs at least two samples", 0, source)
    grade = data["grade"] if "grade" in data else np.zeros(times.size)
    return Cycle(name, times, data[speed_col] * SPEED_COLUMNS[speed_col], grade)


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
