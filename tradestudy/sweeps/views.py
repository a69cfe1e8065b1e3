"""The sweep pages: the list, a new sweep, a sweep's table, charts and Pareto front."""

from __future__ import annotations

import math

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db import transaction
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from simcore.procedures import PROCEDURES
from tradestudy.choices import RunStatus
from tradestudy.formatting import (
    as_number,
    capitalised,
    choice_label,
    exact,
    figure_definition,
    figure_heading,
    heading,
    number,
    spec_path_label,
    test_label,
    yes_no,
)
from tradestudy.models import Sweep
from tradestudy.pages import apply_errors
from tradestudy.sweeps import services as sweep_services
from tradestudy.sweeps.forms import SENSE_WORDS, SweepForm


@login_required
def sweep_list(request):
    rows = Sweep.objects.select_related("architecture__project").only(
        "uuid",
        "name",
        "architecture__name",
        "architecture__project__name",
        "parameters",
        "tests",
        "status",
        "progress",
        "points",
        "submitted_at",
        "created_at",
    )
    rows = access.visible(rows, request.user)
    return render(request, "tradestudy/sweep_list.html", {"sweeps": rows})


@login_required
@editor_somewhere
def sweep_new(request):
    form = SweepForm(
        request.POST or None,
        initial={"architecture": request.GET.get("architecture")},
        user=request.user,
    )
    if request.method == "POST" and form.is_valid():
        data = form.cleaned_data
        try:
            with transaction.atomic():
                sweep = sweep_services.define_sweep(
                    data["architecture"],
                    data["parameters"],
                    list(data["tests"]),
                    name=data["name"],
                    strategy=data["strategy"],
                    regen=data["regen"],
                    objectives=data["objectives"],
                    description=data["description"],
                    user=request.user,
                )
                sweep_services.submit_sweep(sweep, user=request.user)
        except ValidationError as exc:
            apply_errors(
                form, exc, {"parameters": "parameter_1", "objectives": "objective_1"}, "name"
            )
        else:
            return redirect("tradestudy:sweep-detail", sweep.uuid)
    status = 400 if request.method == "POST" else 200
    return render(request, "tradestudy/sweep_form.html", {"form": form}, status=status)


def _figure_key(flat_keys: list[str], figure: str) -> str | None:
    if figure in flat_keys:
        return figure
    matches = [k for k in flat_keys if k.split(".", 1)[1] == figure]
    return matches[0] if matches else None


def sweep_charts(sweep: Sweep, table: dict) -> list[dict]:
    """Each figure against the first parameter (a line per value of the second, if any), and
    the Pareto front of the two objectives."""
    columns, rows = table["columns"], table["rows"]
    paths = [p["path"] for p in sweep.parameters]
    at = {name: i for i, name in enumerate(columns)}
    done = [r for r in rows if r[at["status"]] == RunStatus.SUCCEEDED]
    if not done:
        return []
    figure_columns = [
        c
        for c in columns[len(paths) + 3 : -1]
        if all(isinstance(r[at[c]], (int, float)) and not isinstance(r[at[c]], bool) for r in done)
    ]

    def title(column: str) -> str:
        return column_heading(column, paths, sweep.tests)

    charts = []
    groups: list[tuple[str, list]] = [("", done)]
    if len(paths) == 2:
        seconds = list(dict.fromkeys(r[at[paths[1]]] for r in done))
        groups = [
            (f"{title(paths[1])} = {exact(v)}", [r for r in done if r[at[paths[1]]] == v])
            for v in seconds
        ]
    for n, column in enumerate(figure_columns):
        charts.append(
            {
                "id": f"chart-figure-{n}",
                "title": f"{title(column)} vs {title(paths[0])}",
                "traces": [
                    {
                        "type": "scatter",
                        "mode": "lines+markers",
                        "name": label or title(column),
                        "x": [r[at[paths[0]]] for r in group],
                        "y": [r[at[column]] for r in group],
                    }
                    for label, group in groups
                ],
                "layout": {
                    "xaxis": {"title": {"text": title(paths[0])}},
                    "yaxis": {"title": {"text": title(column)}},
                    "showlegend": len(groups) > 1,
                },
            }
        )
    objectives = sweep.objectives or []
    keys = [_figure_key(figure_columns, o[0]) for o in objectives]
    if len(objectives) == 2 and all(keys):
        x_key, y_key = keys
        front = sorted(
            (r for r in done if r[at["pareto"]]), key=lambda r: (r[at[x_key]], r[at[y_key]])
        )

        def label(r):
            return ", ".join(f"{title(p)} = {exact(r[at[p]])}" for p in paths)

        charts.insert(
            0,
            {
                "id": "chart-pareto",
                "title": f"Pareto front: {title(x_key)} ({SENSE_WORDS.get(objectives[0][1])}) vs "
                f"{title(y_key)} ({SENSE_WORDS.get(objectives[1][1])})",
                "traces": [
                    {
                        "type": "scatter",
                        "mode": "markers",
                        "name": "all points",
                        "x": [r[at[x_key]] for r in done],
                        "y": [r[at[y_key]] for r in done],
                        "text": [label(r) for r in done],
                        "marker": {"color": "#9aa5b1", "size": 8},
                    },
                    {
                        "type": "scatter",
                        "mode": "lines+markers",
                        "name": "Pareto front",
                        "x": [r[at[x_key]] for r in front],
                        "y": [r[at[y_key]] for r in front],
                        "text": [label(r) for r in front],
                        "marker": {"color": "#d9534f", "size": 11},
                        "line": {"color": "#d9534f"},
                    },
                ],
                "layout": {
                    "xaxis": {"title": {"text": title(x_key)}},
                    "yaxis": {"title": {"text": title(y_key)}},
                },
            },
        )
    return charts


# The bookkeeping columns of a sweep's table, by their headings.
COLUMN_HEADINGS = {"point": "Point", "status": "Status", "pareto": "Pareto front", "error": "Error"}


def column_heading(column: str, paths: list[str], tests: list[str]) -> str:
    """A column of the sweep's table as its reader names it: a swept spec path in words, a
    figure by its heading ("IVM to 60 mph (s)"), a test's strategy and regen setting."""
    if column in paths:
        return spec_path_label(column)
    if column in COLUMN_HEADINGS:
        return COLUMN_HEADINGS[column]
    test, _, key = column.partition(".")
    if key in ("strategy", "regen"):
        return f"{capitalised(key)} ({test_label(test)})"
    definition = figure_definition(test, key)
    label = capitalised(definition.label)
    if len(tests) > 1 and not label.startswith(test_label(test)):
        label = f"{test_label(test)}: {definition.label}"
    return heading(label, definition.unit)


def _cell(column: str, value, paths: list[str]) -> dict:
    """One value of the table as text (a strategy keeps its code, shown with its tooltip)."""
    test, _, key = column.partition(".")
    if value is None or value == "":
        return {"text": ""}
    if column in paths:
        return {"text": exact(value), "num": True}
    if column == "status":
        return {"text": choice_label(RunStatus, value)}
    if key == "strategy":
        return {"text": str(value), "strategy": str(value)}
    if isinstance(value, bool):
        return {"text": yes_no(value)}
    if column != "point" and as_number(value) is not None:
        return {"text": number(value, figure_definition(test, key).decimals), "num": True}
    return {"text": str(value), "num": column == "point"}


def _display_rows(table: dict, paths: list[str]) -> list[dict]:
    columns = table["columns"]
    pareto = columns.index("pareto")
    rows = []
    for row in table["rows"]:
        cells = [_cell(c, v, paths) for c, v in zip(columns, row, strict=True)]
        cells[pareto] = {"text": "yes" if row[pareto] else ""}
        rows.append({"pareto": row[pareto], "cells": cells})
    return rows


def values_text(values: list) -> str:
    """A swept parameter's values: "11 values, 2,300 to 3,300 in steps of 100", or each
    value when they are not evenly spaced (``;`` between them, as a value may hold commas)."""
    count = f"{len(values)} value{'s' if len(values) != 1 else ''}"
    steps = [b - a for a, b in zip(values, values[1:])]
    if len(values) > 2 and all(math.isclose(s, steps[0], rel_tol=1e-9) for s in steps):
        first, last, step = exact(values[0]), exact(values[-1]), exact(steps[0])
        return f"{count}, {first} to {last} in steps of {step}"
    return f"{count}: {'; '.join(exact(v) for v in values)}"


def objective_text(objective: list[str], tests: list[str]) -> str:
    """A Pareto objective in words: "IVM to 60 mph (s), lowest"."""
    figure, sense = objective[0], objective[1] if len(objective) > 1 else "min"
    test, _, key = figure.rpartition(".")
    if not test:
        test = next((t for t in tests if t in PROCEDURES and PROCEDURES[t].figure(key)), "")
    words = "lowest" if sense == "min" else "highest"
    return f"{figure_heading(test, key)}, {words}"


@login_required
def sweep_detail(request, uuid):
    sweeps_ = Sweep.objects.select_related("architecture__project")
    sweep = get_object_or_404(access.visible(sweeps_, request.user), uuid=uuid)
    table = sweep_services.sweep_table(sweep)
    paths = [p["path"] for p in sweep.parameters]
    finished = sweep.submitted_at is not None and sweep.status in (
        RunStatus.SUCCEEDED,
        RunStatus.FAILED,
    )
    return render(
        request,
        "tradestudy/sweep_detail.html",
        {
            "sweep": sweep,
            "columns": [column_heading(c, paths, sweep.tests) for c in table["columns"]],
            "rows": _display_rows(table, paths),
            "parameters": [
                {"label": spec_path_label(p["path"]), "values": values_text(p["values"])}
                for p in sweep.parameters
            ],
            "objectives": [objective_text(o, sweep.tests) for o in sweep.objectives or []],
            "front": table["front"],
            "charts": sweep_charts(sweep, table) if finished else [],
            "submitted": sweep.submitted_at is not None,
            "may_edit": may_edit(request.user, sweep),
            "api_url": reverse("api:sweep-detail", args=[sweep.uuid]),
        },
    )


@login_required
@require_POST
def sweep_submit(request, uuid):
    """Queue the runs of a sweep defined but never submitted (a shipped example)."""
    sweeps_ = Sweep.objects.select_related("architecture")
    sweep = get_object_or_404(access.visible(sweeps_, request.user), uuid=uuid)
    access.require_object(request.user, sweep, access.WRITE, "running the sweep")
    try:
        sweep_services.submit_defined(sweep, user=request.user)
    except ValidationError as exc:
        messages.info(request, exc.messages[0])
    return redirect("tradestudy:sweep-detail", uuid)
