"""Running a PSC logic scenario (:mod:`simcore.scenario`): the tick loop over the PSC and the
HV plant, the judging of each expectation, and the result."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

from .etrs import ETRS_TRANSITIONS, REFUSAL_REASONS, Range
from .hvplant import FAULT_CHOICES, HvPlant
from .powermode import (
    POWER_MODE_TRANSITIONS,
    PowerMode,
)
from .psc import PscInputs, PscLogic
from .scenario import (
    INPUT_SIGNALS,
    TRACE_SIGNALS,
    Expectation,
    Scenario,
    is_number,
    load_scenario,
    parse_scenario,
)


@dataclass
class ScenarioResult:
    """The outcome of one scenario run.

    Attributes
    ----------
    scenario : Scenario
        The validated scenario.
    passed : bool
        True when every expectation passed.
    expectations : list of dict
        Per expectation: the check, its window in absolute time, pass/fail, the observed time.
    time_s : list of float
        Tick times.
    trace : dict of str to list
        Every signal of :data:`TRACE_SIGNALS`, one value per tick.
    events : dict
        Power-mode and range transitions, faults and refused shifts, each with its time.
    coverage : dict
        The states visited and the transitions taken (as strings) by each machine.
    wall_time_s : float
        Time the run took.
    """

    scenario: Scenario
    passed: bool
    expectations: list
    time_s: list
    trace: dict
    events: dict
    coverage: dict
    wall_time_s: float

    def to_dict(self) -> dict:
        """The JSON object printed by ``python -m simcore scenario FILE --json``."""
        final = {name: values[-1] for name, values in self.trace.items()}
        return {
            "scenario": self.scenario.name,
            "passed": self.passed,
            "requirements": list(self.scenario.requirements),
            "description": self.scenario.description,
            "expectations": self.expectations,
            "trace_summary": {
                "duration_s": self.scenario.duration_s,
                "tick_s": self.scenario.tick_s,
                "ticks": len(self.time_s),
                **self.events,
                "final": final,
            },
            "coverage": self.coverage,
            "wall_time_s": self.wall_time_s,
        }


def _contactor(closed: bool) -> str:
    return "closed" if closed else "open"


def simulate_scenario(scenario: Scenario) -> tuple[list, dict, dict, PscLogic]:
    """Run the scenario's inputs through the PSC logic and the plant; return the raw trace."""
    tick = scenario.tick_s
    n_ticks = int(round(scenario.duration_s / tick)) + 1
    psc = PscLogic(scenario.power_config, scenario.etrs_config)
    values = dict(scenario.initial)
    plant = HvPlant(scenario.plant_config)
    last_commands = psc.power.outputs
    events = list(scenario.events)
    next_event = 0
    time_s: list[float] = []
    trace: dict[str, list] = {name: [] for name in TRACE_SIGNALS}
    log = {"power_mode_transitions": [], "range_transitions": [], "faults": [], "refusals": []}
    for k in range(n_ticks):
        t = round(k * tick, 9)
        request = None
        while next_event < len(events) and events[next_event][0] <= t + 1e-9:
            changes = dict(events[next_event][2])
            request = changes.pop("range_request", request)
            values.update(changes)
            next_event += 1
        faults = {name: values[f"{name}_fault"] for name in FAULT_CHOICES}
        if faults != plant.faults:
            # An injected fault shows on the tick it is injected: move the plant by zero time.
            plant.faults = faults
            plant.step(last_commands, 0.0)
        power_in = plant.feedback(
            key_on=values["key_on"],
            eds_closed=values["eds_closed"],
            isolation_ok=values["isolation_ok"],
            fault_reset=values["fault_reset"],
        )
        out = psc.step(
            PscInputs(
                power_in,
                request,
                values["brake_pressed"],
                values["vehicle_speed_mps"],
                values["axle_torque_request_front_nm"],
                values["axle_torque_request_rear_nm"],
            ),
            tick,
        )
        p, e = out.power, out.etrs
        if psc.power.last_transition is not None:
            edge = psc.power.last_transition
            log["power_mode_transitions"].append(
                {"time_s": t, "from": edge.source, "to": edge.target, "trigger": edge.trigger}
            )
            if edge.target == PowerMode.FAULT.value:
                log["faults"].append({"time_s": t, "fault": p.fault})
        for edge in psc.etrs.last_transitions:
            log["range_transitions"].append(
                {"time_s": t, "from": edge.source, "to": edge.target, "trigger": edge.trigger}
            )
        if e.refusal:
            log["refusals"].append(
                {"time_s": t, "request": str(request), "reason": e.refusal, "text": e.refusal_text}
            )
        row = {name: values[name] for name in INPUT_SIGNALS if name in values}
        row.update(
            range_request=None if request is None else str(request),
            power_mode=p.state.value,
            propulsion_active=p.propulsion_active,
            fault=p.fault,
            battery_contactors=_contactor(p.battery_contactors),
            precharge_contactor=_contactor(p.precharge_contactor),
            hv_bus_contactors=_contactor(p.hv_bus_contactors),
            inverter_enable_front=p.inverters_enabled,
            inverter_enable_rear=p.inverters_enabled,
            battery_contactors_feedback=_contactor(power_in.battery_contactors_closed),
            hv_bus_contactors_feedback=_contactor(power_in.hv_bus_contactors_closed),
            dc_link_voltage_v=power_in.dc_link_voltage_v,
            inverter_front_ready=power_in.inverter_front_ready,
            inverter_rear_ready=power_in.inverter_rear_ready,
            range=e.range.value,
            direction_cmd_front=e.direction_cmd,
            direction_cmd_rear=e.direction_cmd,
            shift_refusal=e.refusal,
            shift_refusal_text=e.refusal_text,
            axle_torque_cmd_front_nm=out.axle_torque_cmd_front_nm,
            axle_torque_cmd_rear_nm=out.axle_torque_cmd_rear_nm,
        )
        for name in TRACE_SIGNALS:
            trace[name].append(row.get(name))
        time_s.append(t)
        plant.step(p, tick)
        last_commands = p
    return time_s, trace, log, psc


def _equal(a, b, tolerance: float) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b  # True must not equal 1
    if is_number(a) and is_number(b):
        return abs(a - b) <= tolerance
    return a == b


def _anchor_time(exp: Expectation, scenario: Scenario, time_s: list, trace: dict):
    if exp.after is None:
        return 0.0
    if isinstance(exp.after, str):
        t_event = next(t for t, label, _ in scenario.events if label == exp.after)
        # The tick on which the change took effect.
        return next((t for t in time_s if t >= t_event - 1e-9), None)
    values = trace[exp.after["signal"]]
    for k in range(1, len(values)):
        if _equal(values[k], exp.after["value"], exp.tolerance) and not _equal(
            values[k - 1], exp.after["value"], exp.tolerance
        ):
            return time_s[k]
    return None


def _judge(exp: Expectation, anchor: float, time_s: list, values: list, end_s: float) -> dict:
    """Pass/fail of one expectation whose anchor is at ``anchor`` (s)."""
    lo, hi = exp.within_s if exp.within_s else (0.0, end_s - anchor)
    w_lo, w_hi = anchor + lo, anchor + hi
    hits = [_equal(v, exp.value, exp.tolerance) for v in values]
    window = [k for k, t in enumerate(time_s) if w_lo - 1e-9 <= t <= w_hi + 1e-9]
    if exp.check == "becomes":
        k = next((k for k, t in enumerate(time_s) if t >= anchor - 1e-9 and hits[k]), None)
        passed = k is not None and w_lo - 1e-9 <= time_s[k] <= w_hi + 1e-9
        if k is None:
            message = "never took the value"
        else:
            message = "ok" if passed else "took the value outside the window"
    elif exp.check == "holds":
        k = next((k for k in window if not hits[k]), None)
        passed = bool(window) and k is None
        if not window:
            message = "the window holds no tick"
        else:
            message = "ok" if passed else f"was {json.dumps(values[k])}"
    else:  # never
        k = next((k for k in window if hits[k]), None)
        passed = k is None
        message = "ok" if passed else "took the value inside the window"
    observed = None if k is None else time_s[k]
    return {
        "passed": passed,
        "anchor_time_s": anchor,
        "window_s": [round(w_lo, 9), round(w_hi, 9)],
        "observed_s": None if observed is None else round(observed - anchor, 9),
        "observed_time_s": observed,
        "message": message,
    }


def evaluate(scenario: Scenario, time_s: list, trace: dict) -> list[dict]:
    """Judge every expectation of ``scenario`` on a trace; one dict per expectation.

    ``observed_s`` is, relative to the anchor, the tick that decided the check: for
    ``becomes`` the first tick with the value, for ``holds`` the first tick without it, for
    ``never`` the first tick with it (None when there is none).
    """
    results = []
    for exp in scenario.expectations:
        out = {
            "index": exp.index,
            "signal": exp.signal,
            "check": exp.check,
            "value": exp.value,
            "after": exp.after,
            "within_s": list(exp.within_s) if exp.within_s else None,
        }
        anchor = _anchor_time(exp, scenario, time_s, trace)
        if anchor is None:
            out.update(
                passed=False,
                anchor_time_s=None,
                window_s=None,
                observed_s=None,
                observed_time_s=None,
                message="the anchor never occurred",
            )
        else:
            out.update(_judge(exp, anchor, time_s, trace[exp.signal], time_s[-1]))
        results.append(out)
    return results


def run_scenario(doc_or_path: dict | str | Path) -> ScenarioResult:
    """Run one scenario: a parsed document (dict) or the path of a scenario file.

    Raises
    ------
    ScenarioError
        When the document is invalid; the message names the field or the JSON line.
    """
    start = time.perf_counter()
    scenario = (
        parse_scenario(doc_or_path) if isinstance(doc_or_path, dict) else load_scenario(doc_or_path)
    )
    time_s, trace, log, psc = simulate_scenario(scenario)
    expectations = evaluate(scenario, time_s, trace)
    coverage = {
        "power_mode_states": sorted(psc.power.visited),
        "power_mode_transitions": sorted(str(e) for e in psc.power.fired),
        "ranges": sorted(psc.etrs.visited),
        "etrs_transitions": sorted(str(e) for e in psc.etrs.fired),
        "refusal_reasons": sorted(psc.etrs.refusals),
    }
    return ScenarioResult(
        scenario=scenario,
        passed=all(e["passed"] for e in expectations),
        expectations=expectations,
        time_s=time_s,
        trace=trace,
        events=log,
        coverage=coverage,
        wall_time_s=time.perf_counter() - start,
    )


def coverage_universe() -> dict:
    """Everything a complete scenario set must visit, in the keys of ``coverage``."""
    return {
        "power_mode_states": sorted(s.value for s in PowerMode),
        "power_mode_transitions": sorted(str(e) for e in POWER_MODE_TRANSITIONS),
        "ranges": sorted(r.value for r in Range),
        "etrs_transitions": sorted(str(e) for e in ETRS_TRANSITIONS),
        "refusal_reasons": sorted(REFUSAL_REASONS),
    }
