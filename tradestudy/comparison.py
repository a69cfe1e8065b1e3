"""The architecture comparison: figures from stored runs, the strategy and range tables, and
the chart specs of the comparison page (drawn in the browser by evstudy/web/static/web/charts.js).

Which run stands for each figure is tradestudy.figures's rule: the newest succeeded run of the
architecture's current spec (never a sweep point); a stale run's figure is marked as stale and
never wins a row. Time series stay in the
database and are fetched by the page from the runs' series endpoint, so the page itself stays
small; envelopes and pedal maps are computed here from simcore's drive-unit model.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from django.urls import reverse

from simcore import procedures
from simcore.optimal import build_uo_table, envelope_limits
from simcore.procedures import PROCEDURES
from simcore.procedures.base import LAUNCH_S
from simcore.spec import parse_spec
from simcore.strategies import causal_strategies
from simcore.units import MPH_TO_MPS, MPS_TO_MPH, RPM_TO_RADPS
from simcore.vehicle import Vehicle
from tradestudy.choices import strategy_legend
from tradestudy.figures import ArchitectureFigures, figures_of
from tradestudy.formatting import DASH, exact, signed, test_label
from tradestudy.models import Architecture, Run

# Every shipped test and its headline figures, from simcore's registry (simcore.procedures).
ALL_TESTS = PROCEDURES.names()
TRACE_CYCLES = procedures.names(procedures.ENERGY)
STRATEGY_CYCLES = ("udds", "hwfet")
# Strategies a controller runs step by step; GO (non-causal) is an offline lower bound over a
# whole cycle, not a controller a team would compare run by run here: it stays available
# through studies and the API.
TABLE_STRATEGIES = causal_strategies()
PEDAL_SPEEDS_MPH = (0, 30, 60, 90)
SERIES_NAMES = "speed_mps,reference_mps,soc,axle_torque_front_nm,axle_torque_rear_nm"

# (procedure, figure) of every headline figure
HEADLINE = tuple((proc, fig) for proc, fig in procedures.all_figures() if fig.headline)
ENERGY_KEY = "energy_kwh_per_100mi"


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if np.isfinite(value) else None


def missing_combinations(
    table: list[ArchitectureFigures],
) -> list[tuple[Architecture, str, str, bool | None]]:
    """The runs the comparison lacks, a stale run counting as lacking: every test with the
    spec's own settings (but a test the spec's strategy cannot run: GO on a performance test),
    and the strategy table's cycles for every strategy with regen on and off."""
    missing = []
    for entry in table:
        arch = entry.architecture
        for test in ALL_TESTS:
            if procedures.refusal(entry.strategy, test):
                continue
            if not entry.standing(test).current:
                missing.append((arch, test, "", None))
        for cycle in STRATEGY_CYCLES:
            for strategy in TABLE_STRATEGIES:
                for regen in (True, False):
                    if not entry.standing(cycle, strategy, regen, key=ENERGY_KEY).current:
                        missing.append((arch, cycle, strategy, regen))
    return missing


def spec_rows(architectures: list[Architecture]) -> list[tuple[str, list[str]]]:
    """The spec table: one row per property, one column per architecture."""

    def unit_text(unit) -> str:
        if unit is None:
            return DASH
        torque = f", {exact(unit.peak_torque_nm)} N·m" if unit.peak_torque_nm else ""
        ratio = f", ratio {exact(unit.gear_ratio)}" if unit.gear_ratio else ""
        return f"{unit.name or 'generic'}: {exact(unit.peak_power_kw)} kW{torque}{ratio}"

    def number(value, unit="") -> str:
        # a spec's value as it was given, with its unit
        return DASH if value is None else f"{exact(value)}{unit}"

    rows = [
        ("Layout", [a.layout for a in architectures]),
        ("Body", [a.body.name for a in architectures]),
        ("Mass", [number(a.body.mass_kg, " kg") for a in architectures]),
        ("Drag coefficient", [number(a.body.drag_coefficient) for a in architectures]),
        ("Frontal area", [number(a.body.frontal_area_m2, " m²") for a in architectures]),
        (
            "Battery",
            [
                number(a.battery.capacity_kwh, " kWh") if a.battery else "default"
                for a in architectures
            ],
        ),
        ("Front drive unit", [unit_text(a.front_drive_unit) for a in architectures]),
        ("Rear drive unit", [unit_text(a.rear_drive_unit) for a in architectures]),
        ("Strategy", [a.strategy for a in architectures]),
        ("Regen", ["on" if a.regen else "off" for a in architectures]),
    ]
    return rows


def _mark_best(cells: list[dict], better: str) -> None:
    """Mark the best current value of a row (ties all marked); stale values never win."""
    values = [c["value"] for c in cells if c["current"] and c["value"] is not None]
    if better not in ("lower", "higher") or len(values) < 2:
        return
    best = min(values) if better == "lower" else max(values)
    for c in cells:
        c["best"] = c["current"] and c["value"] is not None and c["value"] == best


def _deltas(cells: list[dict], baseline: int, decimals: int) -> None:
    """Each value's difference from the baseline column's (both current)."""
    base = None
    if 0 <= baseline < len(cells) and cells[baseline]["current"]:
        base = cells[baseline]["value"]
    for index, c in enumerate(cells):
        if base is None or not c["current"] or c["value"] is None or index == baseline:
            continue
        c["delta"] = signed(c["value"] - base, decimals)


def figure_rows(table: list[ArchitectureFigures], baseline: int = 0) -> list[dict]:
    """The headline figures: one row per figure, one cell per architecture, the best current
    value of each row marked and every value's delta from the baseline column."""
    rows = []
    for proc, fig in HEADLINE:
        cells = [entry.figure(proc.name, fig.key).cell() for entry in table]
        _mark_best(cells, fig.better)
        _deltas(cells, baseline, fig.decimals)
        rows.append(
            {
                "label": fig.label,
                "unit": fig.unit,
                "test": proc.name,
                "key": fig.key,
                "better": fig.better,
                "cells": cells,
                "values": [c["value"] for c in cells],
            }
        )
    return rows


def strategy_table(table: list[ArchitectureFigures]) -> list[dict]:
    """Energy per strategy, cycle and regen setting, per architecture; rows without any
    figure are left out. Each cell is a figure cell (stale ones marked)."""
    out = []
    for entry in table:
        rows = []
        for strategy in TABLE_STRATEGIES:
            cells = [
                entry.figure(cycle, ENERGY_KEY, strategy, regen).cell()
                for cycle in STRATEGY_CYCLES
                for regen in (True, False)
            ]
            if any(c["value"] is not None for c in cells):
                rows.append({"strategy": strategy, "cells": cells})
        for index in range(len(STRATEGY_CYCLES) * 2):
            _mark_best([row["cells"][index] for row in rows], "lower")
        out.append({"architecture": entry.architecture, "rows": rows})
    return out


def range_rows(table: list[ArchitectureFigures]) -> list[dict]:
    rows = []
    for entry in table:
        battery = entry.architecture.battery
        rows.append(
            {
                "architecture": entry.architecture,
                "capacity_kwh": battery.capacity_kwh if battery else None,
                "udds": entry.figure("udds", "range_mi").cell(),
                "hwfet": entry.figure("hwfet", "range_mi").cell(),
                "combined": entry.figure("range", "range_combined_mi").cell(),
                "adjusted": entry.figure("range", "range_adjusted_mi").cell(),
            }
        )
    return rows


# ---------------------------------------------------------------------------------------------
# Charts


def series_url(run: Run, part: str, names: str = SERIES_NAMES) -> str:
    return f"{reverse('api:run-series', args=[run.pk])}?part={part}&names={names}"


# Every chart of the comparison gives an architecture the same colour (plotly's first five) and
# an axle the same colour and dash.
ARCHITECTURE_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd")
AXLE_COLOURS = {"front": "#1b5fa6", "rear": "#e8590c"}
AXLE_DASH = {"front": "solid", "rear": "dash"}
REFERENCE_LINE = {"dash": "dot", "color": "#222", "width": 1.5}

# Where each performance procedure of simcore.procedures steps its pedal (or brake) in
# simulation time, and what its chart's time axis counts: the chart starts LEAD_IN_S before the
# step instead of at the standstill or cruise the procedure settles in first.
PERFORMANCE_STEPS = {
    "ivm60": (LAUNCH_S, "time from launch (s)"),
    "0-100": (LAUNCH_S, "time from launch (s)"),
    "50-70": (80.0, "time from the pedal step (s)"),
    "braking": (40.0, "time from brake application (s)"),
}
LEAD_IN_S = 2.0
SPEED_AXIS = {"title": {"text": "speed (mph)"}}
TIME_AXIS = {"title": {"text": "time (s)"}}
# A cycle's speed chart: the speed over the reference, and beneath it their difference.
SPEED_PANELS = [
    {"title": "speed", "weight": 2, "yaxis": SPEED_AXIS},
    {"title": "speed error: vehicle minus reference", "yaxis": {"title": {"text": "error (mph)"}}},
]


def _colour(index: int) -> str:
    return ARCHITECTURE_COLOURS[index % len(ARCHITECTURE_COLOURS)]


def _name_once(traces: list[dict]) -> None:
    """One legend entry per legend group: the group's first trace names it for every panel."""
    named = set()
    for trace in traces:
        trace["showlegend"] = trace["legendgroup"] not in named
        named.add(trace["legendgroup"])


def _reference(name: str) -> dict:
    return {"y": "reference_mps", "name": name, "scale": MPS_TO_MPH, "line": REFERENCE_LINE}


def _speed_error(name: str, colour: str, group: str) -> dict:
    """The vehicle's speed minus the reference's, in the error panel of SPEED_PANELS."""
    return {
        "y": "speed_mps",
        "minus": "reference_mps",
        "scale": MPS_TO_MPH,
        "name": f"{name} error",
        "panel": 1,
        "line": {"color": colour, "width": 1},
        "legendgroup": group,
        "showlegend": False,
    }


def run_chart(run: Run, part: str, chart_id: str = "chart-run") -> dict:
    """Speed against the reference of one part of one run, the reference drawn over the speed.
    A performance test is plotted from its pedal (or brake) step; a cycle has the speed error
    beneath."""
    title = f"{run.architecture.name}: {run.test_label if part == run.test else test_label(part)}"
    url = series_url(run, part, "speed_mps,reference_mps")
    speed = {"y": "speed_mps", "name": "speed", "scale": MPS_TO_MPH, "line": {"color": _colour(0)}}
    reference = _reference("reference")
    if part in PERFORMANCE_STEPS:
        step_s, time_title = PERFORMANCE_STEPS[part]
        source = {"url": url, "shift_s": step_s, "start_s": -LEAD_IN_S}
        return {
            "id": chart_id,
            "title": title,
            "fetch": [{**source, "traces": [speed, reference]}],
            "layout": {"xaxis": {"title": {"text": time_title}}, "yaxis": SPEED_AXIS},
        }
    error = _speed_error("speed", _colour(0), "speed")
    return {
        "id": chart_id,
        "title": title,
        "fetch": [{"url": url, "traces": [{**speed, "legendgroup": "speed"}, error, reference]}],
        "panels": SPEED_PANELS,
        "layout": {"xaxis": TIME_AXIS},
    }


def trace_charts(table: list[ArchitectureFigures], cycle: str) -> list[dict]:
    """Speed vs reference (the reference on top) with each speed error beneath, front/rear axle
    torque in one panel per architecture, and SoC on ``cycle``, fetched per run: the run
    standing for the architecture's own figure (a stale one named so)."""
    speed, torque, soc, torque_panels = [], [], [], []
    reference_url = None
    for index, entry in enumerate(table):
        standing = entry.standing(cycle)
        run = standing.run
        if run is None:
            continue
        name = entry.architecture.name + (" (stale run)" if standing.stale else "")
        colour, group = _colour(index), f"architecture-{index}"
        url = series_url(run, cycle)
        reference_url = reference_url or url
        line = {"color": colour}
        vehicle = {"y": "speed_mps", "name": name, "scale": MPS_TO_MPH, "line": line}
        speed.append(
            {
                "url": url,
                "traces": [{**vehicle, "legendgroup": group}, _speed_error(name, colour, group)],
            }
        )
        axle_traces = [
            {
                "y": f"axle_torque_{axle}_nm",
                "name": axle,
                "panel": len(torque_panels),
                "line": {"color": AXLE_COLOURS[axle], "width": 1},
                "legendgroup": axle,
            }
            for axle, unit_id in (
                ("front", entry.architecture.front_drive_unit_id),
                ("rear", entry.architecture.rear_drive_unit_id),
            )
            if unit_id
        ]
        torque_panels.append({"title": name})
        torque.append({"url": url, "traces": axle_traces})
        soc.append({"url": url, "traces": [{**vehicle, "y": "soc", "scale": 100}]})
    if not speed:
        return []
    _name_once([trace for source in torque for trace in source["traces"]])
    # last: drawn over the vehicles
    speed.append({"url": reference_url, "traces": [_reference(f"{cycle.upper()} reference")]})
    return [
        {
            "id": "chart-speed",
            "title": f"Speed vs reference, {cycle.upper()}",
            "fetch": speed,
            "panels": SPEED_PANELS,
            "layout": {"xaxis": TIME_AXIS},
        },
        {
            "id": "chart-torque",
            "title": f"Front / rear axle torque, {cycle.upper()}",
            "fetch": torque,
            "panels": torque_panels,
            "shared": "xy",
            "layout": {"xaxis": TIME_AXIS, "yaxis": {"title": {"text": "axle torque (N·m)"}}},
        },
        {
            "id": "chart-soc",
            "title": f"State of charge, {cycle.upper()}",
            "fetch": soc,
            "layout": {"xaxis": TIME_AXIS, "yaxis": {"title": {"text": "SoC (%)"}}},
        },
    ]


def energy_chart(strategies: list[dict]) -> dict | None:
    """Energy per strategy: a panel per cycle and regen setting (those with a figure), a bar
    per architecture in each; only current figures are drawn."""
    panels, traces = [], []
    settings = [(c, r) for c in STRATEGY_CYCLES for r in (True, False)]
    for index, (cycle, regen) in enumerate(settings):
        panel = []
        for number, item in enumerate(strategies):
            shown = [row for row in item["rows"] if row["cells"][index]["current"]]
            if shown:
                panel.append(
                    {
                        "type": "bar",
                        "x": [row["strategy"] for row in shown],
                        "y": [round(row["cells"][index]["value"], 2) for row in shown],
                        "name": item["architecture"].name,
                        "marker": {"color": _colour(number)},
                        "legendgroup": f"architecture-{number}",
                        "panel": len(panels),
                    }
                )
        if panel:
            panels.append({"title": f"{cycle.upper()}, regen {'on' if regen else 'off'}"})
            traces.extend(panel)
    if not traces:
        return None
    _name_once(traces)
    return {
        "id": "chart-energy",
        "title": "Energy per strategy",
        "traces": traces,
        "panels": panels,
        "columns": 2,
        "shared": "xy",
        "layout": {"barmode": "group", "yaxis": {"title": {"text": "kWh/100 mi"}}},
    }


# The loss terms of a run's loss_breakdown drawn as stacked bars, with their labels: per unit,
# then the battery's own and the auxiliary load.
# (key, label, front colour, rear colour): the front unit's terms in blues, the rear's in oranges.
UNIT_LOSS_TERMS = (
    ("copper", "copper", "#08306b", "#7f2704"),
    ("iron", "iron", "#2171b5", "#d94801"),
    ("windage", "windage", "#6baed6", "#fd8d3c"),
    ("constant", "inverter and stray (constant)", "#9ecae1", "#fdae6b"),
    ("map", "motor-inverter (map)", "#4292c6", "#f16913"),
    ("gearbox", "gearbox", "#c6dbef", "#fdd0a2"),
    ("synchronisation", "clutch synchronisation", "#deebf7", "#fee6ce"),
)
OTHER_LOSS_TERMS = (
    ("battery_resistance", "battery resistance", "#525252"),
    ("auxiliary", "auxiliary load", "#bdbdbd"),
)


def loss_breakdown(table: list[ArchitectureFigures], cycle: str, regen: bool) -> dict:
    """Where each strategy's energy goes on ``cycle``: the loss terms of every architecture and
    strategy that has a run reporting them (a stacked bar chart), and beside them each unit's
    idle time, the unit switches and the penalised cost."""
    columns = []  # (architecture, strategy, results)
    for entry in table:
        for strategy in TABLE_STRATEGIES:
            standing = entry.standing(cycle, strategy, regen, key=ENERGY_KEY)
            results = (standing.run.results or {}) if standing.current else {}
            if isinstance(results.get("loss_breakdown"), dict):
                columns.append((entry.architecture, strategy, results))
    setting = "on" if regen else "off"
    title = f"Where the energy goes, {cycle.upper()}, regen {setting} (kWh/100 mi)"
    rows = [
        {
            "architecture": arch,
            "strategy": strategy,
            "energy": _number(results.get("energy_kwh_per_100mi")),
            "idle_front_s": _number((results.get("unit_idle_s") or {}).get("front")),
            "idle_rear_s": _number((results.get("unit_idle_s") or {}).get("rear")),
            "switches": results.get("unit_switches"),
            "penalised_cost_kj": _number(results.get("penalised_cost_kj")),
        }
        for arch, strategy, results in columns
    ]
    if not columns:
        return {"chart": None, "rows": [], "title": title}
    breakdowns = [r["loss_breakdown"] for _, _, r in columns]
    terms = []  # (name, colour, value per column): each unit's terms that it has, then the rest
    for index, axle in enumerate(("front", "rear")):
        for key, label, *colours in UNIT_LOSS_TERMS:
            values = [_number((b.get(axle) or {}).get(key)) for b in breakdowns]
            if any(values):
                terms.append((f"{axle} {label}", colours[index], values))
    for key, label, colour in OTHER_LOSS_TERMS:
        terms.append((label, colour, [_number(b.get(key)) for b in breakdowns]))
    # a panel per architecture, a stacked bar per strategy in it
    architectures = list({arch.pk: arch for arch, _, _ in columns}.values())
    traces = []
    for name, colour, values in terms:
        for panel, arch in enumerate(architectures):
            mine = [k for k, (a, _, _) in enumerate(columns) if a.pk == arch.pk]
            traces.append(
                {
                    "type": "bar",
                    "x": [columns[k][1] for k in mine],
                    "y": [values[k] for k in mine],
                    "name": name,
                    "marker": {"color": colour},
                    "legendgroup": name,
                    "panel": panel,
                }
            )
    _name_once(traces)
    chart = {
        "id": f"chart-losses-{'on' if regen else 'off'}",
        "title": title.replace(" (kWh/100 mi)", ""),
        "traces": traces,
        "panels": [{"title": arch.name} for arch in architectures],
        "shared": "xy",
        "layout": {"barmode": "stack", "yaxis": {"title": {"text": "loss (kWh/100 mi)"}}},
    }
    return {"chart": chart, "rows": rows, "title": title}


def uo_split_maps(vehicles: list[tuple[Architecture, Vehicle]]) -> list[dict]:
    """UO's front share of the total axle torque over wheel speed and total, per two-unit
    architecture (the look-up table the source plots): 0 rear alone, 1 front alone."""
    charts = []
    for index, (arch, vehicle) in enumerate(vehicles):
        if vehicle.front is None or vehicle.rear is None:
            continue
        table = build_uo_table(vehicle)
        share = np.asarray(table.front_share, float)
        totals = table.total_nm
        lo_f, hi_f, lo_r, hi_r = envelope_limits(vehicle, table.wheel_speed_radps)
        # beyond what both axles can give at a speed there is no split to show
        feasible = (totals[None, :] <= (hi_f + hi_r)[:, None] + 1e-9) & (
            totals[None, :] >= (lo_f + lo_r)[:, None] - 1e-9
        )
        share = np.where(feasible, share, np.nan)
        # the zero-total column has no split to show
        keep = totals != 0.0
        mph = table.wheel_speed_radps * vehicle.radius_m / MPH_TO_MPS
        charts.append(
            {
                "id": f"chart-uo-map-{index}",
                "title": f"UO front share, {arch.name}",
                "traces": [
                    {
                        "type": "heatmap",
                        "x": np.round(mph, 1).tolist(),
                        "y": np.round(totals[keep], 0).tolist(),
                        "z": [
                            [None if np.isnan(v) else v for v in row]
                            for row in np.round(share[:, keep].T, 3).tolist()
                        ],
                        "zmin": 0.0,
                        "zmax": 1.0,
                        "colorscale": "Viridis",
                        "colorbar": {"title": {"text": "front share"}},
                        "hovertemplate": "%{x} mph, %{y} N·m: front %{z}<extra></extra>",
                    }
                ],
                "layout": {
                    "xaxis": {"title": {"text": "speed (mph)"}},
                    "yaxis": {"title": {"text": "total axle torque (N·m), negative: regen"}},
                },
            }
        )
    return charts


def _vehicle(architecture: Architecture) -> Vehicle:
    return Vehicle(parse_spec(architecture.to_spec()))


def envelope_chart(vehicles: list[tuple[Architecture, Vehicle]]) -> dict:
    """Motoring (positive) and regen (negative) motor torque limits over motor speed: one curve
    per drive unit, both limits in it, coloured by architecture and dashed by axle."""
    traces = []
    for index, (arch, vehicle) in enumerate(vehicles):
        for axle, unit in vehicle.units.items():
            speed_radps = np.linspace(0.0, unit.max_speed_radps * 0.999, 120)
            rpm = (speed_radps / RPM_TO_RADPS).round(0).tolist()
            motoring = np.round(unit.max_torque_nm(speed_radps), 2).tolist()
            regen = np.round(-unit.max_regen_torque_nm(speed_radps), 2).tolist()
            traces.append(
                {
                    "type": "scatter",
                    "mode": "lines",
                    "x": [*rpm, None, *rpm],  # the gap parts the motoring and the regen limit
                    "y": [*motoring, None, *regen],
                    "name": f"{arch.name} {axle} ({unit.name})",
                    "line": {"color": _colour(index), "dash": AXLE_DASH.get(axle, "solid")},
                }
            )
    return {
        "id": "chart-envelopes",
        "title": "Torque-speed envelopes of the drive units",
        "traces": traces,
        "layout": {
            "xaxis": {"title": {"text": "motor speed (rpm)"}},
            "yaxis": {"title": {"text": "motor torque (N·m), negative: regen"}},
        },
    }


def pedal_charts(vehicles: list[tuple[Architecture, Vehicle]]) -> list[dict]:
    """The pedal map: request = pedal^n x available total axle torque at each speed (a panel
    per speed, a curve per architecture)."""
    pedal = np.linspace(0.0, 1.0, 51)
    x = pedal.round(3).tolist()
    fraction, torque = [], []
    for index, (arch, vehicle) in enumerate(vehicles):
        exponent = vehicle.controller["pedal_exponent"]
        line = {"color": _colour(index)}
        fraction.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": x,
                "y": (pedal**exponent).round(4).tolist(),
                "name": f"{arch.name} (n\u00a0=\u00a0{exponent:g})",  # one word when wrapped
                "line": line,
            }
        )
        for panel, speed_mph in enumerate(PEDAL_SPEEDS_MPH):
            wheel_radps = speed_mph * MPH_TO_MPS / vehicle.radius_m
            available = 0.0
            for unit in vehicle.units.values():
                motor = unit.max_torque_nm(np.array([wheel_radps * unit.gear_ratio]))
                available += float(unit.effective_axle_torque(motor)[0])
            torque.append(
                {
                    "type": "scatter",
                    "mode": "lines",
                    "x": x,
                    "y": (pedal**exponent * available).round(1).tolist(),
                    "name": arch.name,
                    "line": line,
                    "legendgroup": f"architecture-{index}",
                    "panel": panel,
                }
            )
    _name_once(torque)
    pedal_axis = {"title": {"text": "pedal position (0-1)"}}
    return [
        {
            "id": "chart-pedal",
            "title": "Pedal map: share of the available torque requested",
            "traces": fraction,
            "layout": {"xaxis": pedal_axis, "yaxis": {"title": {"text": "request fraction"}}},
        },
        {
            "id": "chart-pedal-torque",
            "title": "Pedal map: total axle torque requested",
            "traces": torque,
            "panels": [{"title": f"at {speed:g} mph"} for speed in PEDAL_SPEEDS_MPH],
            "columns": 2,
            "shared": "xy",
            "layout": {"xaxis": pedal_axis, "yaxis": {"title": {"text": "axle torque (N·m)"}}},
        },
    ]


def comparison(architectures: list[Architecture], cycle: str = "udds", baseline: int = 0) -> dict:
    """Everything the comparison page shows, for 2-5 architectures; deltas are against the
    ``baseline``-th architecture."""
    table = figures_of(architectures)
    strategies = strategy_table(table)
    vehicles = [(arch, _vehicle(arch)) for arch in architectures]
    charts = trace_charts(table, cycle)
    energy = energy_chart(strategies)
    if energy is not None:
        charts.append(energy)
    breakdown_cycle = cycle if cycle in STRATEGY_CYCLES else STRATEGY_CYCLES[0]
    losses = [
        {**loss_breakdown(table, breakdown_cycle, regen), "cycle": breakdown_cycle}
        for regen in (False, True)
    ]
    charts.extend(item["chart"] for item in losses if item["chart"] is not None)
    charts.extend(uo_split_maps(vehicles))
    charts.append(envelope_chart(vehicles))
    charts.extend(pedal_charts(vehicles))
    return {
        "architectures": architectures,
        "spec_rows": spec_rows(architectures),
        "figure_rows": figure_rows(table, baseline),
        "baseline": architectures[baseline] if 0 <= baseline < len(architectures) else None,
        "strategy_table": strategies,
        "strategy_columns": [
            f"{cycle.upper()} regen {'on' if regen else 'off'}"
            for cycle in STRATEGY_CYCLES
            for regen in (True, False)
        ],
        "range_rows": range_rows(table),
        "losses": losses,
        "charts": charts,
        "missing": missing_combinations(table),
        # the strategies the page names by their codes, with what each does
        "strategy_legend": strategy_legend(
            [a.strategy for a in architectures]
            + [row["strategy"] for item in strategies for row in item["rows"]]
            + [row["strategy"] for item in losses for row in item["rows"]]
        ),
    }
