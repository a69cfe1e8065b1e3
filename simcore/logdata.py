"""Logged drives: a speed trace recorded on a vehicle with the powertrain signals beside it.

CSV: header ``time_s``, exactly one of ``speed_mps``, ``speed_kph``, ``speed_mph``, and any of
the logged signals of :data:`LOG_SIGNALS` (``motor_torque_front_nm``, ``motor_torque_rear_nm``, or
``motor_torque_nm`` for a vehicle with one drive unit; ``battery_current_a`` positive
discharging; ``battery_voltage_v`` at the terminals; ``soc`` as a fraction 0-1); an optional
``grade`` column (rise/run). Time strictly increasing, every value finite, speed >= 0, no gaps;
unknown columns are rejected. A rejected file names the line at fault, as drive cycles do (both
use the CSV reader of :mod:`simcore.cycles`).

The speed trace becomes a :class:`~simcore.cycles.Cycle` the model is run on; the signals are
what :mod:`simcore.validation` and :mod:`simcore.calibration` compare the simulation with.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .cycles import SPEED_COLUMNS, Cycle, read_csv_header, read_csv_rows
from .errors import CycleError

# Logged signal -> its unit, for reports. motor_torque_nm is resolved to the axle of a vehicle's
# only drive unit when the log is compared with a simulation.
LOG_SIGNALS = {
    "motor_torque_front_nm": "N m",
    "motor_torque_rear_nm": "N m",
    "motor_torque_nm": "N m",
    "battery_current_a": "A",
    "battery_voltage_v": "V",
    "soc": "-",
}
SINGLE_UNIT_TORQUE = "motor_torque_nm"
AXLE_TORQUES = ("motor_torque_front_nm", "motor_torque_rear_nm")


class LogDataError(CycleError):
    """A logged-drive file is invalid; ``line`` is the 1-based line at fault (0 if none)."""


@dataclass(frozen=True)
class LoggedDrive:
    """A logged drive: the time base (s), speed (m/s), grade and the logged signals.

    ``signals`` maps each logged signal name of :data:`LOG_SIGNALS` to its samples, one per
    ``time_s`` entry.
    """

    name: str
    time_s: np.ndarray
    speed_mps: np.ndarray
    grade: np.ndarray
    signals: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    def cycle(self) -> Cycle:
        """The logged speed trace as a drive cycle on the log's own time base."""
        return Cycle(self.name, self.time_s, self.speed_mps, self.grade)

    def to_dict(self) -> dict:
        """JSON-ready: name, the time base, speed, grade and every logged signal as lists."""
        return {
            "name": self.name,
            "time_s": self.time_s.tolist(),
            "speed_mps": self.speed_mps.tolist(),
            "grade": self.grade.tolist(),
            "signals": {k: v.tolist() for k, v in self.signals.items()},
        }


def parse_log_csv(text: str, name: str = "log", source: str = "") -> LoggedDrive:
    """Parse and validate logged-drive CSV text.

    Parameters
    ----------
    text : str
        The CSV text (header on line 1).
    name : str
        Name of the drive, kept on the result.
    source : str
        Where the text came from (a file name), prefixed to error messages.

    Returns
    -------
    LoggedDrive

    Raises
    ------
    LogDataError
        Naming the line at fault (``line`` 1 for the header, 0 for the file as a whole).
    """
    header, reader = read_csv_header(text, source, LogDataError)
    if "time_s" not in header:
        raise LogDataError("header must have a time_s column", 1, source)
    speed_cols = [c for c in header if c in SPEED_COLUMNS]
    if len(speed_cols) != 1:
        raise LogDataError(
            "header must have exactly one of speed_mps, speed_kph, speed_mph", 1, source
        )
    known = ("time_s", "grade", *SPEED_COLUMNS, *LOG_SIGNALS)
    unknown = [c for c in header if c not in known]
    if unknown:
        raise LogDataError(f"unknown column {unknown[0]!r}", 1, source)
    duplicated = [c for c in header if header.count(c) > 1]
    if duplicated:
        raise LogDataError(f"column {duplicated[0]!r} appears twice", 1, source)
    if SINGLE_UNIT_TORQUE in header and any(c in header for c in AXLE_TORQUES):
        raise LogDataError(
            "motor_torque_nm (one drive unit) cannot be given with per-axle motor torques",
            1,
            source,
        )
    speed_col = speed_cols[0]
    signal_cols = [c for c in LOG_SIGNALS if c in header]
    columns = ["time_s", speed_col, *(["grade"] if "grade" in header else []), *signal_cols]

    def check(values: dict[str, float], line_no: int) -> None:
        if values[speed_col] < 0:
            raise LogDataError(
                f"{speed_col} must be >= 0 (got {values[speed_col]:g})", line_no, source
            )
        g = values.get("grade", 0.0)
        if not -1.0 < g < 1.0:
            raise LogDataError(f"grade must lie within (-1, 1) (got {g:g})", line_no, source)
        if "soc" in values and not 0.0 <= values["soc"] <= 1.0:
            raise LogDataError(
                f"soc must lie within [0, 1], a fraction (got {values['soc']:g})", line_no, source
            )
        if values.get("battery_voltage_v", 1.0) <= 0.0:
            raise LogDataError(
                f"battery_voltage_v must be > 0 (got {values['battery_voltage_v']:g})",
                line_no,
                source,
            )

    data = read_csv_rows(reader, header, columns, source, check, LogDataError)
    times = data["time_s"]
    if times.size < 2:
        raise LogDataError("a logged drive needs at least two samples", 0, source)
    grade = data["grade"] if "grade" in data else np.zeros(times.size)
    return LoggedDrive(
        name=name,
        time_s=times,
        speed_mps=data[speed_col] * SPEED_COLUMNS[speed_col],
        grade=grade,
        signals={c: data[c] for c in signal_cols},
    )


def load_log_csv(path: str | Path, name: str | None = None) -> LoggedDrive:
    """Read and validate a logged-drive CSV file (see :func:`parse_log_csv`)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise LogDataError("no such file", 0, str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise LogDataError(f"cannot read ({exc.__class__.__name__})", 0, str(path)) from None
    return parse_log_csv(text, name or path.stem, str(path))


def log_to_csv(log: LoggedDrive) -> str:
    """The CSV text of a logged drive (speed in m/s), which :func:`parse_log_csv` reads back."""
    columns = ["time_s", "speed_mps", "grade", *log.signals]
    arrays = [log.time_s, log.speed_mps, log.grade, *log.signals.values()]
    lines = [",".join(columns)]
    lines += [",".join(repr(float(v)) for v in row) for row in zip(*arrays)]
    return "\n".join(lines) + "\n"
