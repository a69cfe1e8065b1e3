"""Scenario tests of the PSC logic: timed inputs, expected outputs with time windows.

A scenario file (JSON, ``"schema": "psc-scenario/1"``) drives :class:`~simcore.psc.PscLogic`
and the :class:`~simcore.hvplant.HvPlant` model at a fixed tick and checks the trace against its
expectations. :func:`simcore.scenario_run.run_scenario` runs one (a path or a parsed document)
and returns a :class:`~simcore.scenario_run.ScenarioResult`; ``python -m simcore scenario FILE
--json`` prints its ``to_dict()``. The format is specified in docs/psc-logic.md; in short::

    {
      "schema": "psc-scenario/1",
      "name": "power_up_nominal",
      "requirements": ["PSC-PM-001", "PSC-PM-003"],
      "description": "Key on with a healthy EDS and isolation monitor.",
      "duration_s": 2.0,
      "tick_s": 0.01,
      "initial": {"brake_pressed": false},
      "inputs": [{"time_s": 0.1, "label": "key_on", "set": {"key_on": true}}],
      "expect": [
        {"signal": "battery_contactors", "value": "closed", "within_s": [0.0, 0.5],
         "after": "key_on"},
        {"signal": "hv_bus_contactors", "value": "closed", "check": "never", "within_s": [0, 0.1]}
      ]
    }

Timing: tick k is at ``k * tick_s`` for k = 0 .. duration_s / tick_s. An input change at
``time_s`` takes effect on the first tick at or after it. On each tick the plant's feedback (from
the previous tick's commands) and the inputs go to the PSC, then the plant moves on the PSC's
commands. Every trace value is the one of that tick, after the PSC's step.

Expectations (``check``):

- ``becomes`` (default): the first tick at or after the anchor on which ``signal`` equals
  ``value`` lies in the window ``anchor + within_s``;
- ``holds``: ``signal`` equals ``value`` on every tick of the window;
- ``never``: ``signal`` equals ``value`` on no tick of the window.

The anchor (``after``) is the time of the input entry with that ``label``, or, for
``{"signal": ..., "value": ...}``, the first tick on which that signal changes to that value; with
no ``after`` it is time 0. ``within_s`` defaults to the whole scenario after the anchor. Numbers
compare equal within ``tolerance`` (default 1e-9).

Bad documents raise :class:`ScenarioError` naming the field (``expect[2].within_s``) or, for
broken JSON, the line and column.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from .errors import SimcoreInputError
from .etrs import REFUSAL_REASONS, EtrsConfig, Range
from .hvplant import FAULT_CHOICES, HvPlantConfig
from .powermode import (
    DEFAULT_TICK_S,
    PowerMode,
    PowerModeConfig,
    StageTiming,
)
from .units import KPH_TO_MPS

SCHEMA_ID = "psc-scenario/1"
CHECKS = ("becomes", "holds", "never")
_CONTACTOR = ("open", "closed")
_RANGES = tuple(r.value for r in Range)
_STATES = tuple(s.value for s in PowerMode)

# Inputs a scenario may set: name -> kind (bool, number, or a tuple of allowed strings).
INPUT_SIGNALS: dict[str, Any] = {
    "key_on": bool,
    "eds_closed": bool,
    "isolation_ok": bool,
    "fault_reset": bool,
    "brake_pressed": bool,
    "vehicle_speed_mps": float,
    "vehicle_speed_kph": float,
    "range_request": _RANGES,
    "axle_torque_request_front_nm": float,
    "axle_torque_request_rear_nm": float,
    **{f"{name}_fault": choices for name, choices in FAULT_CHOICES.items()},
}
_INITIAL = {
    "key_on": False,
    "eds_closed": True,
    "isolation_ok": True,
    "fault_reset": False,
    "brake_pressed": False,
    "vehicle_speed_mps": 0.0,
    "axle_torque_request_front_nm": 0.0,
    "axle_torque_request_rear_nm": 0.0,
    **{f"{name}_fault": "none" for name in FAULT_CHOICES},
}

# Signals an expectation may name: name -> kind; ``None`` in a tuple means the value may be null.
TRACE_SIGNALS: dict[str, Any] = {
    **{k: v for k, v in INPUT_SIGNALS.items() if k not in ("vehicle_speed_kph", "range_request")},
    "range_request": (*_RANGES, None),
    "power_mode": _STATES,
    "propulsion_active": bool,
    "fault": str,
    "battery_contactors": _CONTACTOR,
    "precharge_contactor": _CONTACTOR,
    "hv_bus_contactors": _CONTACTOR,
    "inverter_enable_front": bool,
    "inverter_enable_rear": bool,
    "battery_contactors_feedback": _CONTACTOR,
    "hv_bus_contactors_feedback": _CONTACTOR,
    "dc_link_voltage_v": float,
    "inverter_front_ready": bool,
    "inverter_rear_ready": bool,
    "range": _RANGES,
    "direction_cmd_front": int,
    "direction_cmd_rear": int,
    "shift_refusal": (*REFUSAL_REASONS, None),
    "shift_refusal_text": str,
    "axle_torque_cmd_front_nm": float,
    "axle_torque_cmd_rear_nm": float,
}

_TOP_KEYS = {
    "schema",
    "name",
    "requirements",
    "description",
    "duration_s",
    "tick_s",
    "initial",
    "calibration",
    "plant",
    "inputs",
    "expect",
    "notes",
}
_EXPECT_KEYS = {"signal", "value", "check", "within_s", "after", "tolerance", "notes"}
_POWER_FIELDS = {f.name for f in fields(PowerModeConfig)}
_ETRS_FIELDS = {f.name for f in fields(EtrsConfig)}
_PLANT_FIELDS = {f.name for f in fields(HvPlantConfig)}


class ScenarioError(SimcoreInputError):
    """A scenario document is invalid; ``field`` is the path of the offending key."""

    def __init__(self, field: str, message: str, source: str = ""):
        self.field = field
        self.message = message
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{field}: {message}" if field else f"{where}{message}")


# -- validation ------------------------------------------------------------------------------


def is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _check_value(where: str, kind, value, *, nullable: bool = False) -> None:
    if value is None and (nullable or (isinstance(kind, tuple) and None in kind)):
        return
    if kind is bool:
        ok = isinstance(value, bool)
        want = "true or false"
    elif kind in (float, int):
        ok = is_number(value)
        want = "a finite number"
    elif kind is str:
        ok = isinstance(value, str)
        want = "a string" + (" or null" if nullable else "")
    else:
        ok = value in kind and value is not None
        want = "one of " + ", ".join("null" if c is None else repr(c) for c in kind)
    if not ok:
        raise ScenarioError(where, f"must be {want}, got {json.dumps(value)}")


def _window(where: str, value) -> tuple[float, float]:
    if not (isinstance(value, list) and len(value) == 2 and all(is_number(v) for v in value)):
        raise ScenarioError(where, "must be a list of two numbers [from_s, to_s]")
    lo, hi = float(value[0]), float(value[1])
    if lo > hi:
        raise ScenarioError(where, f"from_s {lo:g} is after to_s {hi:g}")
    return lo, hi


def _object(where: str, value) -> dict:
    if not isinstance(value, dict):
        raise ScenarioError(where, "must be an object")
    return value


def _settings(where: str, doc: dict, allowed: set) -> dict:
    out = {}
    for key, value in _object(where, doc).items():
        if key not in allowed:
            raise ScenarioError(f"{where}.{key}", "unknown key")
        if key in _POWER_FIELDS and isinstance(
            PowerModeConfig.__dataclass_fields__[key].default, StageTiming
        ):
            lo, hi = _window(f"{where}.{key}", value)
            out[key] = StageTiming(lo, hi)
        elif is_number(value):
            out[key] = float(value)
        else:
            raise ScenarioError(f"{where}.{key}", "must be a finite number")
    return out


@dataclass(frozen=True)
class Expectation:
    """One checked expectation of a scenario."""

    index: int
    signal: str
    value: Any
    check: str = "becomes"
    within_s: tuple[float, float] | None = None
    after: str | dict | None = None
    tolerance: float = 1e-9


@dataclass(frozen=True)
class Scenario:
    """A validated scenario document."""

    name: str
    requirements: tuple[str, ...]
    description: str
    duration_s: float
    tick_s: float
    initial: dict
    events: tuple[tuple[float, str | None, dict], ...]  # (time_s, label, changes)
    expectations: tuple[Expectation, ...]
    power_config: PowerModeConfig
    etrs_config: EtrsConfig
    plant_config: HvPlantConfig
    document: dict = field(repr=False, compare=False, default_factory=dict)


def _changes(where: str, value) -> dict:
    out = {}
    for key, v in _object(where, value).items():
        if key not in INPUT_SIGNALS:
            raise ScenarioError(
                f"{where}.{key}", f"unknown input signal (one of {', '.join(INPUT_SIGNALS)})"
            )
        _check_value(f"{where}.{key}", INPUT_SIGNALS[key], v)
        if key == "vehicle_speed_kph":
            key, v = "vehicle_speed_mps", v * KPH_TO_MPS
        if key == "vehicle_speed_mps" and v < 0:
            raise ScenarioError(f"{where}.{key}", "must be >= 0 (the speed magnitude)")
        out[key] = float(v) if INPUT_SIGNALS.get(key) is float else v
    return out


def parse_scenario(doc: Any, source: str = "") -> Scenario:
    """Validate a scenario document; raise :class:`ScenarioError` naming the first bad field."""
    try:
        return _parse(doc)
    except ScenarioError as exc:
        if source and not exc.args[0].startswith(source):
            raise ScenarioError(exc.field, exc.message, source) from None
        raise


def _parse(doc: Any) -> Scenario:
    if not isinstance(doc, dict):
        raise ScenarioError("", "a scenario must be a JSON object")
    for key in doc:
        if key not in _TOP_KEYS:
            raise ScenarioError(key, "unknown key")
    for key in ("schema", "name", "requirements", "duration_s", "inputs", "expect"):
        if key not in doc:
            raise ScenarioError(key, "required")
    if doc["schema"] != SCHEMA_ID:
        raise ScenarioError("schema", f"must be {SCHEMA_ID!r}, got {json.dumps(doc['schema'])}")
    if not (isinstance(doc["name"], str) and doc["name"].strip()):
        raise ScenarioError("name", "must be a non-empty string")
    reqs = doc["requirements"]
    if not (isinstance(reqs, list) and reqs):
        raise ScenarioError("requirements", "must be a non-empty list of requirement identifiers")
    for i, r in enumerate(reqs):
        if not (isinstance(r, str) and r.strip()):
            raise ScenarioError(f"requirements[{i}]", "must be a non-empty string")
    description = doc.get("description", "")
    if not isinstance(description, str):
        raise ScenarioError("description", "must be a string")
    duration = doc["duration_s"]
    if not (is_number(duration) and duration > 0):
        raise ScenarioError("duration_s", "must be a number > 0")
    tick = doc.get("tick_s", DEFAULT_TICK_S)
    if not (is_number(tick) and 0 < tick <= duration):
        raise ScenarioError("tick_s", "must be a number > 0 and at most duration_s")
    if duration / tick > 1e6:
        raise ScenarioError("tick_s", "more than a million ticks")

    calibration = _settings("calibration", doc.get("calibration", {}), _POWER_FIELDS | _ETRS_FIELDS)
    try:
        power = PowerModeConfig(**{k: v for k, v in calibration.items() if k in _POWER_FIELDS})
        etrs = EtrsConfig(**{k: v for k, v in calibration.items() if k in _ETRS_FIELDS})
    except ValueError as exc:
        raise ScenarioError("calibration", str(exc)) from None
    if power.fault_open_step_s < tick - 1e-12:
        raise ScenarioError("tick_s", "must not exceed calibration fault_open_step_s")
    plant = HvPlantConfig(**_settings("plant", doc.get("plant", {}), _PLANT_FIELDS))

    initial = dict(_INITIAL)
    initial.update(_changes("initial", doc.get("initial", {})))
    if "range_request" in initial:
        raise ScenarioError(
            "initial.range_request", "a range request is an event: put it in inputs"
        )

    if not isinstance(doc["inputs"], list):
        raise ScenarioError("inputs", "must be a list")
    events, labels, last_t = [], {}, 0.0
    for i, item in enumerate(doc["inputs"]):
        where = f"inputs[{i}]"
        _object(where, item)
        for key in item:
            if key not in ("time_s", "label", "set", "notes"):
                raise ScenarioError(f"{where}.{key}", "unknown key")
        t = item.get("time_s")
        if not (is_number(t) and 0 <= t <= duration):
            raise ScenarioError(
                f"{where}.time_s", f"must be a number in [0, duration_s = {duration:g}]"
            )
        if t < last_t:
            raise ScenarioError(
                f"{where}.time_s", f"{t:g} is before the previous entry ({last_t:g})"
            )
        last_t = t
        if "set" not in item:
            raise ScenarioError(f"{where}.set", "required")
        changes = _changes(f"{where}.set", item["set"])
        label = item.get("label")
        if label is not None:
            if not (isinstance(label, str) and label):
                raise ScenarioError(f"{where}.label", "must be a non-empty string")
            if label in labels:
                raise ScenarioError(
                    f"{where}.label", f"{label!r} is already used by inputs[{labels[label]}]"
                )
            labels[label] = i
        events.append((float(t), label, changes))

    if not (isinstance(doc["expect"], list) and doc["expect"]):
        raise ScenarioError("expect", "must be a non-empty list")
    expectations = [_expectation(i, item, labels) for i, item in enumerate(doc["expect"])]
    return Scenario(
        name=doc["name"],
        requirements=tuple(reqs),
        description=description,
        duration_s=float(duration),
        tick_s=float(tick),
        initial=initial,
        events=tuple(events),
        expectations=tuple(expectations),
        power_config=power,
        etrs_config=etrs,
        plant_config=plant,
        document=doc,
    )


def _expectation(i: int, item, labels: dict) -> Expectation:
    where = f"expect[{i}]"
    _object(where, item)
    for key in item:
        if key not in _EXPECT_KEYS:
            raise ScenarioError(f"{where}.{key}", "unknown key")
    signal = item.get("signal")
    if signal not in TRACE_SIGNALS:
        raise ScenarioError(
            f"{where}.signal",
            f"unknown signal {json.dumps(signal)} (one of {', '.join(TRACE_SIGNALS)})",
        )
    if "value" not in item:
        raise ScenarioError(f"{where}.value", "required")
    nullable = signal in ("fault", "shift_refusal_text")
    _check_value(f"{where}.value", TRACE_SIGNALS[signal], item["value"], nullable=nullable)
    check = item.get("check", "becomes")
    if check not in CHECKS:
        raise ScenarioError(f"{where}.check", f"must be one of {', '.join(CHECKS)}")
    within = _window(f"{where}.within_s", item["within_s"]) if "within_s" in item else None
    if within is not None and within[0] < 0 and "after" not in item:
        raise ScenarioError(f"{where}.within_s", "an absolute window cannot start before 0")
    after = item.get("after")
    if isinstance(after, str):
        if after not in labels:
            raise ScenarioError(f"{where}.after", f"no input entry has the label {after!r}")
    elif isinstance(after, dict):
        anchor = _object(f"{where}.after", after)
        if set(anchor) != {"signal", "value"}:
            raise ScenarioError(f"{where}.after", "must have exactly the keys signal and value")
        if anchor["signal"] not in TRACE_SIGNALS:
            raise ScenarioError(
                f"{where}.after.signal", f"unknown signal {json.dumps(anchor['signal'])}"
            )
        _check_value(
            f"{where}.after.value",
            TRACE_SIGNALS[anchor["signal"]],
            anchor["value"],
            nullable=anchor["signal"] in ("fault", "shift_refusal_text"),
        )
    elif after is not None:
        raise ScenarioError(
            f"{where}.after", 'must be an input label or {"signal": ..., "value": ...}'
        )
    tolerance = item.get("tolerance", 1e-9)
    if not (is_number(tolerance) and tolerance >= 0):
        raise ScenarioError(f"{where}.tolerance", "must be a number >= 0")
    return Expectation(i, signal, item["value"], check, within, after, float(tolerance))


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; errors name the file and the field or line."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError("", "no such file", source) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError("", f"cannot read: {exc}", source) from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ScenarioError(
            "", f"line {exc.lineno} column {exc.colno}: {exc.msg}", source
        ) from None
    return parse_scenario(doc, source)


# -- running ---------------------------------------------------------------------------------
