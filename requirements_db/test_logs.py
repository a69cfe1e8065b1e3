"""Test logs: the measured figures of an uploaded test log (CSV with metric,value or a JSON
object), each metric one of the simcore result keys a test case can name."""

from __future__ import annotations

import csv
import io
import json
import math
from typing import Any

from requirements_db.choices import (
    METRICS,
)


class TestLogError(ValueError):
    """A test log file is invalid; ``line`` is the 1-based line at fault (0 if none)."""

    __test__ = False

    def __init__(self, message: str, line: int = 0):
        self.line = line
        self.message = message
        super().__init__(f"line {line}: {message}" if line else message)


def _log_value(metric: Any, value: Any, line: int) -> tuple[str, float]:
    if metric not in METRICS:
        raise TestLogError(f"unknown metric {metric!r} (one of {', '.join(METRICS)})", line)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise TestLogError(f"{metric}: {value!r} is not a number", line) from None
    if isinstance(value, bool) or not math.isfinite(number):
        raise TestLogError(f"{metric}: {value!r} is not a finite number", line)
    return metric, number


def parse_test_log(text: str, file_name: str = "") -> dict[str, float]:
    """metric -> value of a test log: a CSV with header ``metric,value`` (more columns, such
    as ``unit``, are allowed and ignored) or a JSON object ``{metric: value}`` (or
    ``{"metrics": {...}}``). Raises TestLogError naming the line at fault."""
    stripped = text.lstrip()
    if file_name.lower().endswith(".json") or stripped.startswith(("{", "[")):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise TestLogError(f"not valid JSON ({exc.msg})", exc.lineno) from None
        if isinstance(data, dict) and isinstance(data.get("metrics"), dict):
            data = data["metrics"]
        if not isinstance(data, dict) or not data:
            raise TestLogError("must be a JSON object of metric: value")
        return dict(_log_value(metric, value, 0) for metric, value in data.items())
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise TestLogError("is empty")
    header = [cell.strip() for cell in rows[0]]
    if "metric" not in header or "value" not in header:
        raise TestLogError("header must name the columns metric and value", 1)
    metric_at, value_at = header.index("metric"), header.index("value")
    values: dict[str, float] = {}
    for line, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) < len(header):
            raise TestLogError(f"has {len(row)} columns, the header {len(header)}", line)
        metric, value = _log_value(row[metric_at].strip(), row[value_at].strip(), line)
        if metric in values:
            raise TestLogError(f"{metric} given twice", line)
        values[metric] = value
    if not values:
        raise TestLogError("has no values")
    return values
