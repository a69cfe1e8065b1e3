"""The model validation pages: the list, a new validation, a validation's figures and overlays."""

from __future__ import annotations

import math
from collections.abc import Callable

from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db import transaction
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from simcore.logdata import LOG_SIGNALS
from simcore.units import MPS_TO_MPH
from tradestudy.choices import RunStatus
from tradestudy.formatting import heading
from tradestudy.models import RunSeries, ValidationRun
from tradestudy.pages import MAX_CHART_POINTS, apply_errors, thin_out
from tradestudy.validation import services as validation_services
from tradestudy.validation.forms import ValidationForm

SIGNAL_TITLES = {
    "motor_torque_front_nm": "Front motor torque",
    "motor_torque_rear_nm": "Rear motor torque",
    "motor_torque_nm": "Motor torque",
    "battery_current_a": "Battery current",
    "battery_voltage_v": "Battery voltage",
    "soc": "State of charge",
}
# Units of the logged signals as the pages write them (simcore.logdata's "N m"; a fraction, as
# the state of charge, has none).
SIGNAL_UNITS = {"N m": "N·m", "-": ""}


def signal_unit(unit: str) -> str:
    return SIGNAL_UNITS.get(unit, unit)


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
            apply_errors(form, exc, {"log": "file"}, "file")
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
                    "x": thin_out(logged["time_s"], log_step),
                    "y": thin_out(logged["speed_mps"] * MPS_TO_MPH, log_step),
                }
            ],
            "layout": {
                "xaxis": {"title": {"text": "time (s)"}},
                "yaxis": {"title": {"text": "speed (mph)"}},
            },
        }
    ]
    x = thin_out(time, step)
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
                        "y": thin_out(arrays[f"{name}.logged"], step),
                        "line": {"color": "#222"},
                    },
                    {
                        "type": "scatter",
                        "mode": "lines",
                        "name": "simulated",
                        "x": x,
                        "y": thin_out(arrays[f"{name}.simulated"], step),
                        "line": {"color": "#d9534f"},
                    },
                ],
                "layout": {
                    "xaxis": {"title": {"text": "time (s)"}},
                    "yaxis": {
                        "title": {"text": heading(SIGNAL_TITLES.get(name, name), signal_unit(unit))}
                    },
                },
            }
        )
    return charts


# What other apps add to a validation's page, in order: each is called as
# ``section(request, job, state)`` and returns HTML ("" for nothing). ``state`` is what a refused
# POST of that app handed to validation_page (its bound form). The requirements app adds the
# evidence a validation is for (requirements_db.validation_evidence).
PAGE_SECTIONS: list[Callable[..., str]] = []


def validation_page(request, job, *, status: int = 200, state: dict | None = None):
    """A validation's page: its figures, overlays and the sections of PAGE_SECTIONS."""
    finished = job.status == RunStatus.SUCCEEDED
    signals = job.figures.get("signals") or {}
    rows = [
        {
            "name": name,
            "title": SIGNAL_TITLES.get(name, name),
            **figures,
            "unit": signal_unit(figures.get("unit") or LOG_SIGNALS.get(name, "")),
        }
        for name, figures in signals.items()
    ]
    return render(
        request,
        "tradestudy/validation_detail.html",
        {
            "job": job,
            "rows": rows,
            "figures": job.figures,
            "logged_signals": [SIGNAL_TITLES.get(s, s) for s in job.log.signals],
            "charts": validation_charts(job) if finished else [],
            "api_url": reverse("api:validation-detail", args=[job.pk]),
            "sections": [section(request, job, state) for section in PAGE_SECTIONS],
            "finished": finished,
            "may_edit": may_edit(request.user, job),
        },
        status=status,
    )


def validation_of(request, pk):
    """The validation ``pk`` if the user sees it, else 404."""
    jobs_ = ValidationRun.objects.select_related("architecture__project", "log")
    return get_object_or_404(access.visible(jobs_, request.user), pk=pk)


@login_required
def validation_detail(request, pk):
    return validation_page(request, validation_of(request, pk))
