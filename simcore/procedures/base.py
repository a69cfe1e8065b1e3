"""What a test procedure is, the registry of them, and what they share: the time grids of the
performance tests, the crossing times, the tracking and energy figures, and :func:`run_test`.

A procedure is a :class:`Procedure` subclass (or instance) in a module of this package: its
``name`` (what the command line, specs' targets and the database store), ``label``, ``kind``
(``performance``, ``energy`` or ``composite``), the :class:`Figure` s it yields and ``run``.
A composite procedure names the ``parts`` it is made of and ``combine`` s their figures.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..breakdown import loss_breakdown, penalised_cost_j, unit_idle_s, unit_switches
from ..cycles import Cycle, trace_from_points
from ..errors import SimcoreInputError
from ..registry import Registry
from ..result import SimResult
from ..simulate import simulate
from ..spec import VehicleSpec
from ..strategies import STRATEGIES, make_strategy
from ..strategies.global_optimum import run_global_optimum
from ..units import J_PER_KWH, KWH_PER_GALLON_EQUIVALENT, MILE_M, MPH_TO_MPS, MPS_TO_MPH
from ..vehicle import Vehicle

PROCEDURES = Registry("test", instances=True)
ALL = "all"  # every procedure but the composites, then the composites
CYCLE = "cycle"  # an energy run on a given cycle (a library cycle), not a shipped test

PERFORMANCE, ENERGY, COMPOSITE = "performance", "energy", "composite"
LOWER, HIGHER = "lower", "higher"

# Time steps of the performance procedures: coarse while cruising, fine where the figure is taken.
CRUISE_STEP_S = 0.1
EVENT_STEP_S = 0.01
STEP_EDGE_S = 1e-6


LAUNCH_S = 20.0  # the launch tests' reference steps 0 -> 90 mph here


def launch(vehicle: Vehicle, strategy: str, regen: bool, target_mps: float, name: str):
    """Full pedal from standstill (the reference steps 0 -> 90 mph at :data:`LAUNCH_S`), run
    until the vehicle reaches ``target_mps``; the run's SimResult."""
    t = grid((0.0, LAUNCH_S, CRUISE_STEP_S), (LAUNCH_S, LAUNCH_S + 40.0, EVENT_STEP_S))
    trace = [(LAUNCH_S, 0.0), (LAUNCH_S + STEP_EDGE_S, 90 * MPH_TO_MPS)]
    return simulate(
        vehicle,
        trace_from_points(name, trace, t),
        make_strategy(strategy),
        regen,
        stop=lambda k, v, x: v >= target_mps,
    )


@dataclass(frozen=True)
class Figure:
    """One number a procedure reports: its result key, label, unit, decimals shown, which way is
    better (``lower``, ``higher`` or ``""``), and whether it is a headline figure (the compare
    page's and the architecture's)."""

    key: str
    label: str
    unit: str
    decimals: int
    better: str = ""
    headline: bool = False

    def format(self, value) -> str:
        """``value`` with the figure's decimals and unit, or an em dash when there is none."""
        if value is None or not np.isfinite(value):
            return "\u2014"
        return f"{value:,.{self.decimals}f} {self.unit}".strip()


class Procedure:
    """Base class of the test procedures; see the module docstring."""

    name = ""
    label = ""
    description = ""
    kind = PERFORMANCE
    order = 100
    figures: tuple[Figure, ...] = ()
    parts: tuple[str, ...] = ()  # a composite's parts, run first

    def run(self, vehicle: Vehicle, strategy: str, regen: bool, cycle: Cycle | None) -> dict:
        raise NotImplementedError

    def combine(self, parts: dict[str, dict]) -> dict:
        raise NotImplementedError

    def figure(self, key: str) -> Figure | None:
        return next((f for f in self.figures if f.key == key), None)


def procedures(kind: str | None = None) -> list:
    """The registered procedures, in order, of one kind or all."""
    return [p for p in PROCEDURES.entries() if kind is None or p.kind == kind]


def names(kind: str | None = None) -> tuple[str, ...]:
    return tuple(p.name for p in procedures(kind))


def parts_of(test: str) -> tuple[str, ...]:
    """The single tests a run of ``test`` is made of, in the order they are simulated."""
    if test == ALL:
        return tuple(p.name for p in PROCEDURES.entries() if p.kind != COMPOSITE)
    proc = PROCEDURES.get(test)
    return proc.parts if proc is not None and proc.parts else (test,)


def all_figures() -> list[tuple[Procedure, Figure]]:
    """Every (procedure, figure) pair, in the registry's order."""
    return [(p, f) for p in PROCEDURES.entries() for f in p.figures]


def metric_keys() -> tuple[str, ...]:
    """The distinct figure keys, in order: what a requirement or a test case can measure."""
    seen: dict[str, None] = {}
    for _, fig in all_figures():
        seen.setdefault(fig.key, None)
    return tuple(seen)


def figure_of(key: str) -> Figure | None:
    """The first registered figure with this key (keys shared by the energy cycles agree)."""
    return next((f for _, f in all_figures() if f.key == key), None)


def grid(*segments: tuple[float, float, float]) -> np.ndarray:
    """Concatenate (start, end, step) time segments into one strictly increasing grid."""
    parts = [np.arange(a, b, dt) for a, b, dt in segments]
    return np.unique(np.round(np.concatenate(parts), 9))


def crossing_time(t: np.ndarray, y: np.ndarray, level: float, after: float = -np.inf) -> float:
    """First time at or after ``after`` when y reaches ``level`` going up (linear interpolation)."""
    idx = np.nonzero((y >= level) & (t >= after))[0]
    if idx.size == 0:
        return float("nan")
    i = int(idx[0])
    if i == 0 or t[i - 1] < after or y[i - 1] >= level:
        return float(t[i])
    return float(t[i - 1] + (level - y[i - 1]) * (t[i] - t[i - 1]) / (y[i] - y[i - 1]))


def tracking(res: SimResult, start_s: float = -np.inf, end_s: float = np.inf) -> dict:
    window = (res.time_s >= start_s) & (res.time_s <= end_s)
    err = (res.speed_mps - res.reference_mps)[window] * MPS_TO_MPH
    return {
        "max_speed_error_mph": float(np.max(np.abs(err))) if err.size else 0.0,
        "rms_speed_error_mph": float(np.sqrt(np.mean(err**2))) if err.size else 0.0,
    }


TRACKING_FIGURES = (
    Figure("max_speed_error_mph", "largest speed error", "mph", 2, LOWER),
    Figure("rms_speed_error_mph", "RMS speed error", "mph", 2, LOWER),
)


def energy_figures(res: SimResult) -> dict:
    """kWh/100 mi (DC, net at the battery terminals), MPGe (AC), distance and tracking; the
    penalised cost of the run's split, its unit switches, idle times and loss breakdown."""
    distance_mi = float(res.distance_m[-1]) / MILE_M
    battery_kwh = res.energies_j()["battery"] / J_PER_KWH
    kwh_per_mi = battery_kwh / distance_mi
    ac_kwh_per_mi = kwh_per_mi / res.vehicle.battery.charger_efficiency
    return {
        "energy_kwh_per_100mi": 100.0 * kwh_per_mi,
        "mpge": KWH_PER_GALLON_EQUIVALENT / ac_kwh_per_mi if ac_kwh_per_mi > 0 else float("inf"),
        "distance_mi": distance_mi,
        "range_mi": 100.0 * res.vehicle.battery.capacity_kwh / (100.0 * kwh_per_mi),
        **tracking(res),
        "penalised_cost_kj": penalised_cost_j(res) / 1e3,
        "unit_switches": unit_switches(res),
        "unit_idle_s": unit_idle_s(res),
        "loss_breakdown": loss_breakdown(res),
    }


def energy_cycle(vehicle: Vehicle, strategy: str, regen: bool, cycle: Cycle) -> dict:
    """Run an energy cycle; GO (non-causal) plans its split over the whole cycle first."""
    strat = make_strategy(strategy)
    if strat.causal:
        res = simulate(vehicle, cycle, strat, regen)
    else:
        res = run_global_optimum(vehicle, cycle, regen)
    return {**energy_figures(res), "result": res}


def refusal(strategy: str, test: str) -> str | None:
    """Why ``strategy`` cannot run ``test`` (the non-causal optimum on a performance test or
    ``all``), or None; an unknown name is refused elsewhere."""
    strat = STRATEGIES.get(strategy.upper())
    proc = PROCEDURES.get(test)
    if (
        strat is None
        or strat.causal
        or (test != ALL and (proc is None or proc.kind != PERFORMANCE))
    ):
        return None
    return (
        f"strategy {strat.name} is the non-causal whole-cycle optimum and applies to energy "
        f"cycles only ({', '.join((*names(ENERGY), *names(COMPOSITE)))}), not {test!r}"
    )


def public(out: dict) -> dict:
    return {k: v for k, v in out.items() if k != "result"}


def run_test(
    spec: VehicleSpec,
    test: str,
    strategy: str | None = None,
    regen: bool | None = None,
    cycle: Cycle | None = None,
    keep_result: bool = False,
) -> dict:
    """Run one test (or ``all``) on a validated spec; the command line's JSON object.

    ``strategy`` and ``regen`` override the spec's controller; ``cycle`` replaces the trace of an
    energy test (``udds`` etc.) or, with ``test="cycle"``, is run on its own.
    """
    strategy = (strategy or spec.controller["strategy"]).upper()
    regen = spec.controller["regen"] if regen is None else regen
    try:
        make_strategy(strategy)  # fail early on an unknown strategy
    except ValueError as exc:
        raise SimcoreInputError(str(exc)) from None
    proc = PROCEDURES.get(test)
    if test != CYCLE and test != ALL and proc is None:
        raise SimcoreInputError(f"unknown test {test!r} (one of {', '.join((*PROCEDURES, ALL))})")
    refused = refusal(strategy, test)
    if refused:
        raise SimcoreInputError(refused)
    if test == ALL:
        out = {name: run_test(spec, name, strategy, regen, keep_result=keep_result)
               for name in parts_of(ALL)}  # fmt: skip
        for comp in procedures(COMPOSITE):
            out[comp.name] = combined(comp, out, strategy, regen)
        return out
    if test == CYCLE and cycle is None:
        raise SimcoreInputError("test 'cycle' needs a cycle")
    if proc is not None and proc.kind == COMPOSITE:
        parts = {p: run_test(spec, p, strategy, regen) for p in proc.parts}
        return combined(proc, parts, strategy, regen)
    vehicle = Vehicle(spec)
    started = time.perf_counter()
    if test == CYCLE:
        out = energy_cycle(vehicle, strategy, regen, cycle)
    else:
        out = proc.run(vehicle, strategy, regen, cycle)
    wall = time.perf_counter() - started
    result = out.pop("result", None)
    out = {"test": test, "strategy": strategy, "regen": regen, **out, "wall_time_s": wall}
    if keep_result and result is not None:
        out["result"] = result
    return out


def combined(proc: Procedure, parts: dict[str, dict], strategy: str, regen: bool) -> dict:
    """A composite's JSON object from its parts' (their wall times summed)."""
    return {
        "test": proc.name,
        "strategy": strategy,
        "regen": regen,
        **proc.combine(parts),
        "wall_time_s": sum(parts[p]["wall_time_s"] for p in proc.parts),
    }


def combined_of(test: str, parts: dict[str, dict], strategy: str, regen: bool) -> dict:
    """:func:`combined` by the composite's name."""
    return combined(PROCEDURES[test], parts, strategy, regen)
