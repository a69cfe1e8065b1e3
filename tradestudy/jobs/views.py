"""The page of one simulation run: its settings, every figure of every part of its test (an
``all`` or ``range`` run is made of several), which limits bounded the torque, where the energy
went, and the charts of its parts."""

from __future__ import annotations

from typing import Any

from django.contrib.auth.decorators import login_required
from django.shortcuts import get_object_or_404, render

from evstudy.projects import access
from simcore import procedures
from simcore.procedures import PROCEDURES
from simcore.result import ACTIVE_LIMITS
from tradestudy.choices import CYCLE_TEST, RunStatus, strategy_label
from tradestudy.comparison import run_chart
from tradestudy.figures import spec_regen, spec_strategy, staleness
from tradestudy.formatting import as_number, capitalised, figure_definition, number, test_label
from tradestudy.library.part_views import operating_point_links
from tradestudy.models import Run

# Keys of a part's results that are its settings, not figures.
SETTINGS = ("test", "strategy", "regen")
# Keys shown in tables of their own, not as rows of the figures table.
WALL_TIME = "wall_time_s"
UNIT_IDLE = "unit_idle_s"

LIMIT_LABELS = {
    "none": "none (the driver asked for less)",
    "motor_envelope": "motor torque-speed envelope",
    "thermal_derate": "thermal derate",
    "brake_build_up": "brake pressure build-up",
}

# The loss breakdown (simcore.breakdown, kWh/100 mi per term) in the order its two balances
# read: what the battery delivered, then where it went at the wheels.
LOSS_UNIT = "kWh/100 mi"
LOSS_DECIMALS = 2
UNIT_LOSS_LABELS = {
    "copper": "copper",
    "iron": "iron",
    "windage": "windage",
    "constant": "inverter and stray (constant)",
    "map": "motor-inverter (map)",
    "gearbox": "gearbox",
    "synchronisation": "clutch synchronisation",
    "spin_while_idle": "gearbox spin while idle",
}
BATTERY_SIDE = (
    ("wheel_traction", "Traction at the wheels"),
    ("regen_recovered", "Regen recovered at the wheels"),
    ("front", "Front unit"),
    ("rear", "Rear unit"),
    ("auxiliary", "Auxiliary load"),
    ("battery_terminal", "Net DC energy at the battery terminals"),
    ("battery_resistance", "Battery resistance"),
    ("battery_chemical", "Chemical energy drawn from the battery"),
)
WHEEL_SIDE = (
    ("road_load", "Road load"),
    ("grade", "Grade"),
    ("kinetic_change", "Change of kinetic energy"),
    ("friction_brake", "Friction brakes"),
)
TOTAL = "battery_terminal"  # the net DC energy: the battery side's sum
CLOSURES = (
    ("closure_battery", "Battery balance residual"),
    ("closure_wheel", "Wheel balance residual"),
)


@login_required
def run_detail(request, pk):
    rows = Run.objects.select_related(
        "architecture__project",
        "architecture__body",
        "architecture__battery",
        "architecture__front_drive_unit",
        "architecture__rear_drive_unit",
        "study",
        "sweep",
    )
    run = get_object_or_404(access.visible(rows, request.user), pk=pk)
    stored = set(run.series.values_list("part", flat=True))
    parts = [p for p in procedures.parts_of(run.test) if p in stored] + sorted(
        stored - set(procedures.parts_of(run.test))
    )
    part = request.GET.get("part") if request.GET.get("part") in parts else None
    sections = result_sections(run.test, run.results if isinstance(run.results, dict) else {})
    return render(
        request,
        "tradestudy/run_detail.html",
        {
            "run": run,
            "test_label": run_test_label(run),
            "settings": run_settings(run),
            "sections": sections,
            "limits": limits_table(sections),
            "losses": losses_table(sections),
            "charts": run_charts(run, parts, part),
            "parts": [(p, test_label(p)) for p in parts],
            "part": part,
            "unit_maps": operating_point_links(run, part or focus_part(parts)) if parts else [],
            "standing": run_standing(run),
            "status_labels": dict(RunStatus.choices),
        },
    )


def run_test_label(run: Run) -> str:
    """The run's test for a reader ("IVM to 60 mph", "All tests"); a cycle run's, its cycle."""
    if run.test == CYCLE_TEST and run.cycle_trace:
        return f"Drive cycle {run.cycle_trace.get('name', '')}"
    return test_label(run.test)


def run_settings(run: Run) -> dict[str, str]:
    """The strategy and the regen setting the run simulated, said so when they were the spec's."""
    own = " (the spec's own)"
    strategy = run.strategy or spec_strategy(run.spec)
    regen = spec_regen(run.spec) if run.regen is None else run.regen
    return {
        "strategy": strategy_label(strategy) + ("" if run.strategy else own),
        "regen": ("on" if regen else "off") + ("" if run.regen is not None else own),
    }


def focus_part(parts: list[str]) -> str | None:
    """The part whose operating points a multi-part run shows first: its first energy cycle."""
    energy = procedures.names(procedures.ENERGY)
    return next((p for p in parts if p in energy), parts[0] if parts else None)


def run_charts(run: Run, parts: list[str], part: str | None) -> list[dict]:
    """The chosen part's charts; without a choice, a run of one part its charts and a run of
    several a chart of each part."""
    if not parts:
        return []
    if part is not None or len(parts) == 1:
        return [run_chart(run, part or parts[0])]
    return [run_chart(run, name, f"chart-run-{name}") for name in parts]


# ---------------------------------------------------------------------------------------------
# The figures of a run, part by part


def result_sections(test: str, results: dict) -> list[dict]:
    """One section per test whose figures the results hold, parts first: an ``all`` run's
    every test, a ``range`` run's UDDS, HWFET and then its own. Each section has its figure
    rows (label, value with the figure's decimals, unit) and the part's ``active_limits`` and
    ``loss_breakdown`` when it reports them."""
    found: dict[str, dict] = {}

    def walk(name: str, obj: dict) -> None:
        for key, value in obj.items():
            if key in PROCEDURES and isinstance(value, dict):
                walk(key, value)
        if any(_is_figure(k, v) or k == UNIT_IDLE for k, v in obj.items()):
            found.setdefault(name, obj)

    walk(test, results)
    # in the registry's order (a database may hand back the object's keys in another)
    order = {name: index for index, name in enumerate(procedures.names())}
    found = dict(sorted(found.items(), key=lambda item: order.get(item[0], len(order))))
    return [
        {
            "test": name,
            "label": test_label(name),
            "rows": figure_rows(name, obj),
            "active_limits": _mapping(obj, "active_limits"),
            "loss_breakdown": _mapping(obj, "loss_breakdown"),
        }
        for name, obj in found.items()
    ]


def _mapping(results: dict, key: str) -> dict | None:
    value = results.get(key)
    return value if isinstance(value, dict) else None


def _is_figure(key: str, value: Any) -> bool:
    return key not in SETTINGS and (value is None or as_number(value) is not None)


def figure_rows(test: str, results: dict) -> list[dict]:
    """The figures of one part, in the procedure's order, then any other it reports; the idle
    time of each unit; the wall time last."""
    proc = PROCEDURES.get(test)
    keys = [f.key for f in proc.figures if f.key in results] if proc is not None else []
    keys += [k for k, v in results.items() if k not in keys and k != WALL_TIME and _is_figure(k, v)]
    rows = [_row(test, key, key, results[key]) for key in keys]
    idle = results.get(UNIT_IDLE)
    if isinstance(idle, dict):
        for axle, seconds in idle.items():
            rows.append(_row(test, UNIT_IDLE, f"{UNIT_IDLE}.{axle}", seconds, f"{axle} unit"))
    if WALL_TIME in results:
        rows.append(_row(test, WALL_TIME, WALL_TIME, results[WALL_TIME]))
    return rows


def _row(test: str, key: str, name: str, value: Any, of: str = "") -> dict:
    definition = figure_definition(test, key)
    label = capitalised(definition.label)
    return {
        "name": f"{test}.{name}",
        "label": f"{label}, {of}" if of else label,
        "value": number(value, definition.decimals),
        "unit": definition.unit,
    }


def _labelled(key: str, labels: dict[str, str]) -> str:
    return capitalised(labels.get(key, key.replace("_", " ")))


def limits_table(sections: list[dict]) -> dict | None:
    """The share of each performance test that each limit bounded the torque (%), one column
    per test; limits that bounded no test are left out."""
    columns = [s for s in sections if s["active_limits"]]
    if not columns:
        return None
    reported = (name for s in columns for name in s["active_limits"])
    names = list(dict.fromkeys([*ACTIVE_LIMITS, "none", *reported]))
    rows = []
    for name in names:
        shares = [as_number(s["active_limits"].get(name)) for s in columns]
        if any(shares):
            rows.append(
                {
                    "label": _labelled(name, LIMIT_LABELS),
                    "cells": [number(None if v is None else 100 * v, 1) for v in shares],
                }
            )
    return {"columns": [s["label"] for s in columns], "rows": rows}


def losses_table(sections: list[dict]) -> dict | None:
    """Where each energy test's energy went (kWh/100 mi per term), one column per test: the
    battery side of the balance, the wheel side, and the residual of each balance (%)."""
    columns = [s["loss_breakdown"] for s in sections if s["loss_breakdown"]]
    if not columns:
        return None

    def cells(values: list[Any], scale: float = 1.0, decimals: int = LOSS_DECIMALS) -> list[str]:
        return [number(None if as_number(v) is None else v * scale, decimals) for v in values]

    def group(terms, title: str) -> dict:
        rows = []
        for key, label in terms:
            values = [b.get(key) for b in columns]
            if any(isinstance(v, dict) for v in values):  # a unit's own terms
                names = dict.fromkeys(
                    [*UNIT_LOSS_LABELS, *(n for v in values if isinstance(v, dict) for n in v)]
                )
                for name in names:
                    own = [(v or {}).get(name) if isinstance(v, dict) else None for v in values]
                    if any(v is not None for v in own):
                        term = _labelled(name, UNIT_LOSS_LABELS).lower()
                        rows.append({"label": f"{label}: {term}", "cells": cells(own)})
            elif any(v is not None for v in values):
                rows.append({"label": label, "cells": cells(values), "total": key == TOTAL})
        return {"title": title, "rows": rows}

    known = {k for k, _ in (*BATTERY_SIDE, *WHEEL_SIDE, *CLOSURES)}
    reported = dict.fromkeys(key for b in columns for key in b)
    others = [(key, _labelled(key, {})) for key in reported if key not in known]
    groups = [group(BATTERY_SIDE, "Battery side"), group((*WHEEL_SIDE, *others), "Wheel side")]
    residuals = [
        {"label": label, "cells": cells([b.get(key) for b in columns], 100)}
        for key, label in CLOSURES
        if any(key in b for b in columns)
    ]
    if residuals:
        groups.append({"title": "Balance residuals (%)", "rows": residuals})
    return {
        "columns": [s["label"] for s in sections if s["loss_breakdown"]],
        "unit": LOSS_UNIT,
        "groups": [g for g in groups if g["rows"]],
    }


def run_standing(run: Run) -> dict:
    """Whether the run's figures are its architecture's own: a sweep point's never are, and
    a run of an older spec (or simcore) is stale, with what changed."""
    if run.sweep_id is not None:
        return {"sweep": run.sweep, "reasons": ()}
    return {
        "sweep": None,
        "reasons": staleness(run.spec, run.simcore_version, run.architecture.to_spec()),
    }
