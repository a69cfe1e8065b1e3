"""The pages of model validation, parameter sweeps, calibration and the FASTSim import: a form
that submits the job, and a page that follows its progress (polling the job's API resource)
and then shows its results and charts. Function views; every page needs a login, shows only the
jobs of the user's projects (another project's job is a 404) and submits a job only for an
editor of the architecture's project (a 403 otherwise)."""

from __future__ import annotations

import math
import re

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db import transaction
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from requirements_db.history import acting_as
from requirements_db.services import verify_with_validation
from simcore.errors import SpecError
from simcore.logdata import LOG_SIGNALS
from simcore.units import MPS_TO_MPH
from tradestudy.analysis_forms import (
    AttachValidationForm,
    CalibrationForm,
    FastsimImportForm,
    MeasuredTargetFormSet,
    SweepForm,
    ValidationForm,
)
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.calibration import services as calibration_services
from tradestudy.choices import RunStatus
from tradestudy.forms import ArchitectureForm
from tradestudy.models import Architecture, CalibrationJob, RunSeries, Sweep, ValidationRun
from tradestudy.sweeps import services as sweep_services
from tradestudy.validation import services as validation_services

MAX_CHART_POINTS = 4000
SIGNAL_TITLES = {
    "motor_torque_front_nm": "Front motor torque",
    "motor_torque_rear_nm": "Rear motor torque",
    "motor_torque_nm": "Motor torque",
    "battery_current_a": "Battery current",
    "battery_voltage_v": "Battery voltage",
    "soc": "State of charge",
}


def _apply_errors(form, exc: ValidationError, fields: dict[str, str], fallback: str) -> None:
    """Report a service's ValidationError on the form fields it names."""
    for key, errors in exc.message_dict.items():
        target = fields.get(key, key if key in form.fields else fallback)
        form.add_error(target, errors)


def _thin(values, step: int) -> list:
    return [None if not math.isfinite(v) else round(float(v), 6) for v in values[::step]]


# ---------------------------------------------------------------------------------------------
# Validation


@login_required
def validation_list(request):
    jobs_ = ValidationRun.objects.select_related("architecture__project", "log").defer(
        "overlays", "spec", "log__data"
    )
    jobs_ = access.visible(jobs_, request.user)
    return render(request, "tradestudy/validation_list.html", {"validations": jobs_[:200]})


@login_required
@editor_somewhere
def validation_new(request):
    form = ValidationForm(request.POST or None, request.FILES or None, user=request.user)
    if request.method == "POST" and form.is_valid():
        data = form.cleaned_data
        upload = data["file"]
        try:
            with transaction.atomic():
                log = validation_services.store_drive_log(
                    form.logged_drive,
                    architecture=data["architecture"],
                    file_name=upload.name or "",
                    user=request.user,
                    project=data["architecture"].project,
                )
                job = validation_services.submit_validation(
                    data["architecture"],
                    log,
                    data["strategy"],
                    {"on": True, "off": False}.get(data["regen"]),
                    data["resample_s"],
                    user=request.user,
                )
        except ValidationError as exc:
            _apply_errors(form, exc, {"log": "file"}, "file")
        else:
            return redirect("tradestudy:validation-detail", job.pk)
    status = 400 if request.method == "POST" else 200
    return render(request, "tradestudy/validation_form.html", {"form": form}, status=status)


def validation_charts(job: ValidationRun) -> list[dict]:
    """The logged speed trace, and each logged signal against the simulated one."""
    arrays = job.overlay_arrays()
    time = arrays.get("time_s")
    if time is None:
        return []
    step = max(1, math.ceil(time.size / MAX_CHART_POINTS))
    signals = job.figures.get("signals") or {}
    log = job.log
    logged = RunSeries.unpack(log.data, log.names)
    log_step = max(1, math.ceil(logged["time_s"].size / MAX_CHART_POINTS))
    figures = job.figures
    speed_note = ""
    if figures.get("rms_speed_error_mph") is not None:
        speed_note = f" (simulated tracks it: rms error {figures['rms_speed_error_mph']:.2f} mph)"
    charts = [
        {
            "id": "chart-speed",
            "title": f"Logged speed{speed_note}",
            "traces": [
                {
                    "type": "scatter",
                    "mode": "lines",
                    "name": "logged speed",
                    "x": _thin(logged["time_s"], log_step),
                    "y": _thin(logged["speed_mps"] * MPS_TO_MPH, log_step),
                }
            ],
            "layout": {
                "xaxis": {"title": {"text": "time (s)"}},
                "yaxis": {"title": {"text": "speed (mph)"}},
            },
        }
    ]
    x = _thin(time, step)
    for name in LOG_SIGNALS:
        if f"{name}.logged" not in arrays:
            continue
        unit = (signals.get(name) or {}).get("unit") or LOG_SIGNALS[name]
        charts.append(
            {
                "id": f"chart-{name}",
                "title": SIGNAL_TITLES.get(name, name),
                "traces": [
                    {
                        "type": "scatter",
                        "mode": "lines",
                        "name": "logged",
                        "x": x,
                        "y": _thin(arrays[f"{name}.logged"], step),
                        "line": {"color": "#222"},
                    },
                    {
                        "type": "scatter",
                        "mode": "lines",
                        "name": "simulated",
                        "x": x,
                        "y": _thin(arrays[f"{name}.simulated"], step),
                        "line": {"color": "#d9534f"},
                    },
                ],
                "layout": {
                    "xaxis": {"title": {"text": "time (s)"}},
                    "yaxis": {"title": {"text": f"{name} ({unit})"}},
                },
            }
        )
    return charts


def _validation_page(request, job, attach_form=None):
    finished = job.status == RunStatus.SUCCEEDED
    editable = may_edit(request.user, job)
    signals = job.figures.get("signals") or {}
    rows = [
        {"name": name, "title": SIGNAL_TITLES.get(name, name), **figures}
        for name, figures in signals.items()
    ]
    evidence = list(
        access.visible(job.verifications.select_related("test_case"), request.user).order_by(
            "-judged_at"
        )
    )
    charts = validation_charts(job) if finished else []
    return render(
        request,
        "tradestudy/validation_detail.html",
        {
            "job": job,
            "rows": rows,
            "figures": job.figures,
            "charts": charts,
            "api_url": reverse("api:validation-detail", args=[job.pk]),
            "attach_form": (attach_form or _attach_form(job)) if finished and editable else None,
            "evidence": evidence,
            "finished": finished,
            "may_edit": editable,
        },
        status=400 if attach_form is not None else 200,
    )


def _attach_form(job, data=None):
    return AttachValidationForm(data, project_id=access.project_id_of(job))


def _validation(request, pk):
    """The validation ``pk`` if the user sees it, else 404."""
    jobs_ = ValidationRun.objects.select_related("architecture__project", "log")
    return get_object_or_404(access.visible(jobs_, request.user), pk=pk)


@login_required
def validation_detail(request, pk):
    return _validation_page(request, _validation(request, pk))


@login_required
@require_POST
def validation_attach(request, pk):
    """Attach a succeeded validation to a test case judging one of its figures."""
    job = _validation(request, pk)
    access.require_object(request.user, job, access.WRITE, "attaching evidence")
    form = _attach_form(job, request.POST)
    if form.is_valid():
        test_case = form.cleaned_data["test_case"]
        try:
            with acting_as(request.user):
                verification = verify_with_validation(
                    test_case, job, user=request.user, note=form.cleaned_data["note"]
                )
        except ValidationError as exc:
            _apply_errors(form, exc, {"validation": "test_case"}, "test_case")
        else:
            messages.success(
                request,
                f"{test_case.identifier}: {verification.verdict} ({test_case.criterion_text}, "
                f"measured {verification.measured_value:g})",
            )
            return redirect("tradestudy:validation-detail", job.pk)
    return _validation_page(request, job, attach_form=form)


# ---------------------------------------------------------------------------------------------
# Sweeps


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
            _apply_errors(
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
    charts = []
    groups: list[tuple[str, list]] = [("", done)]
    if len(paths) == 2:
        seconds = list(dict.fromkeys(r[at[paths[1]]] for r in done))
        groups = [
            (f"{paths[1]} = {v:g}", [r for r in done if r[at[paths[1]]] == v]) for v in seconds
        ]
    for n, column in enumerate(figure_columns):
        charts.append(
            {
                "id": f"chart-figure-{n}",
                "title": f"{column} vs {paths[0]}",
                "traces": [
                    {
                        "type": "scatter",
                        "mode": "lines+markers",
                        "name": label or column,
                        "x": [r[at[paths[0]]] for r in group],
                        "y": [r[at[column]] for r in group],
                    }
                    for label, group in groups
                ],
                "layout": {
                    "xaxis": {"title": {"text": paths[0]}},
                    "yaxis": {"title": {"text": column}},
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
            return ", ".join(f"{p} = {r[at[p]]:g}" for p in paths)

        charts.insert(
            0,
            {
                "id": "chart-pareto",
                "title": f"Pareto front: {objectives[0][0]} ({objectives[0][1]}) vs "
                f"{objectives[1][0]} ({objectives[1][1]})",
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
                    "xaxis": {"title": {"text": x_key}},
                    "yaxis": {"title": {"text": y_key}},
                },
            },
        )
    return charts


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _display_rows(table: dict) -> list[dict]:
    pareto = table["columns"].index("pareto")
    rows = []
    for row in table["rows"]:
        cells = [_cell(v) for v in row]
        cells[pareto] = "yes" if row[pareto] else ""
        rows.append({"pareto": row[pareto], "cells": cells})
    return rows


@login_required
def sweep_detail(request, uuid):
    sweeps_ = Sweep.objects.select_related("architecture__project")
    sweep = get_object_or_404(access.visible(sweeps_, request.user), uuid=uuid)
    table = sweep_services.sweep_table(sweep)
    finished = sweep.submitted_at is not None and sweep.status in (
        RunStatus.SUCCEEDED,
        RunStatus.FAILED,
    )
    return render(
        request,
        "tradestudy/sweep_detail.html",
        {
            "sweep": sweep,
            "columns": table["columns"],
            "rows": _display_rows(table),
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
    with transaction.atomic():
        sweeps_ = Sweep.objects.select_for_update(of=("self",)).select_related("architecture")
        sweep = get_object_or_404(access.visible(sweeps_, request.user), uuid=uuid)
        access.require_object(request.user, sweep, access.WRITE, "running the sweep")
        if sweep.submitted_at is not None or sweep.runs.exists():
            messages.info(request, "this sweep was submitted already")
        else:
            sweep_services.submit_sweep(sweep, user=request.user)
    return redirect("tradestudy:sweep-detail", uuid)


# ---------------------------------------------------------------------------------------------
# Calibration

TARGET_INDEX = re.compile(r"^targets\[(\d+)\]")


@login_required
def calibration_list(request):
    rows = CalibrationJob.objects.select_related(
        "architecture__project", "calibrated_architecture"
    ).defer("spec", "results", "targets")
    rows = access.visible(rows, request.user)
    return render(request, "tradestudy/calibration_list.html", {"calibrations": rows[:200]})


@login_required
@editor_somewhere
def calibration_new(request):
    post = request.method == "POST"
    form = CalibrationForm(request.POST or None, request.FILES or None, user=request.user)
    formset = MeasuredTargetFormSet(request.POST or None, prefix="measured")
    if post and form.is_valid() & formset.is_valid():
        data = form.cleaned_data
        measured = [f.target() for f in formset.forms]
        positions = [i for i, t in enumerate(measured) if t is not None]
        targets = [measured[i] for i in positions]
        try:
            with transaction.atomic():
                if form.logged_drive is not None:
                    log = validation_services.store_drive_log(
                        form.logged_drive,
                        architecture=data["architecture"],
                        file_name=data["log"].name or "",
                        user=request.user,
                        project=data["architecture"].project,
                    )
                    targets.insert(0, {"log": log.pk})
                    positions.insert(0, None)
                if not targets:
                    raise ValidationError(
                        {"log": "give a logged drive or at least one measured result"}
                    )
                job = calibration_services.submit_calibration(
                    data["architecture"],
                    list(data["parameters"]),
                    targets,
                    data["bounds"],
                    data["strategy"],
                    data["regen"],
                    max_nfev=data["max_nfev"],
                    name=data["name"],
                    user=request.user,
                )
        except ValidationError as exc:
            for key, errors in exc.message_dict.items():
                if key != "targets":
                    form.add_error(key if key in form.fields else None, errors)
                    continue
                for error in errors:
                    match = TARGET_INDEX.match(error)
                    at = positions[int(match.group(1))] if match else None
                    if at is None:
                        form.add_error("log", error)
                    else:
                        formset.forms[at].add_error("metric", error)
        else:
            return redirect("tradestudy:calibration-detail", job.pk)
    return render(
        request,
        "tradestudy/calibration_form.html",
        {"form": form, "formset": formset},
        status=400 if post else 200,
    )


@login_required
def calibration_detail(request, pk):
    jobs_ = CalibrationJob.objects.select_related(
        "architecture__project", "calibrated_architecture"
    )
    job = get_object_or_404(access.visible(jobs_, request.user), pk=pk)
    results = job.results or {}
    parameters = results.get("parameters") or []
    fitted = [
        {
            "path": p,
            "initial": results["initial"].get(p),
            "fitted": results["fitted"].get(p),
            "sigma": results["sigma"].get(p),
            "at_bound": results["at_bound"].get(p),
        }
        for p in parameters
    ]
    correlation = [
        (p, row) for p, row in zip(parameters, results.get("correlation") or [], strict=False)
    ]
    compare_url = ""
    if job.calibrated_architecture_id:
        compare_url = (
            f"{reverse('tradestudy:compare')}?architectures={job.architecture_id}"
            f"&architectures={job.calibrated_architecture_id}"
        )
    return render(
        request,
        "tradestudy/calibration_detail.html",
        {
            "job": job,
            "results": results,
            "fitted": fitted,
            "parameters": parameters,
            "correlation": correlation,
            "targets": results.get("targets") or [],
            "compare_url": compare_url,
            "api_url": reverse("api:calibration-detail", args=[job.pk]),
        },
    )


# ---------------------------------------------------------------------------------------------
# FASTSim import


@login_required
@require_POST
@editor_somewhere
def architecture_import_fastsim(request):
    """Create an architecture, in the chosen project, from an uploaded FASTSim 3 vehicle
    file."""

    form = FastsimImportForm(request.POST, request.FILES, user=request.user)
    if form.is_valid():
        document = form.document
        if form.cleaned_data["name"]:
            document["name"] = form.cleaned_data["name"]
        project = form.cleaned_data["project"]
        if Architecture.objects.filter(project=project, name=document.get("name")).exists():
            form.add_error("name", "an architecture with this name already exists in the project")
        else:
            try:
                with transaction.atomic():
                    architecture = architecture_from_spec(
                        document, project=form.cleaned_data["project"]
                    )
            except SpecError as exc:
                form.add_error("file", f"{exc.field}: {exc.message}" if exc.field else exc.message)
            else:
                messages.success(request, f"architecture {architecture.name} imported from FASTSim")
                return redirect(
                    f"{reverse('tradestudy:study-new')}?architectures={architecture.pk}"
                )
    return render(
        request,
        "tradestudy/architecture_form.html",
        {"form": ArchitectureForm(user=request.user), "fastsim_form": form},
        status=400,
    )
