"""The model validation pages: the list, a new validation, a validation's figures and overlays."""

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
from requirements_db.history import acting_as
from requirements_db.services import verify_with_validation
from simcore.logdata import LOG_SIGNALS
from simcore.units import MPS_TO_MPH
from tradestudy.choices import RunStatus
from tradestudy.models import RunSeries, ValidationRun
from tradestudy.pages import MAX_CHART_POINTS, apply_errors, thin_out
from tradestudy.validation import services as validation_services
from tradestudy.validation.forms import AttachValidationForm, ValidationForm

SIGNAL_TITLES = {
    "motor_torque_front_nm": "Front motor torque",
    "motor_torque_rear_nm": "Rear motor torque",
    "motor_torque_nm": "Motor torque",
    "battery_current_a": "Battery current",
    "battery_voltage_v": "Battery voltage",
    "soc": "State of charge",
}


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
            apply_errors(form, exc, {"validation": "test_case"}, "test_case")
        else:
            messages.success(
                request,
                f"{test_case.identifier}: {verification.verdict} ({test_case.criterion_text}, "
                f"measured {verification.measured_value:g})",
            )
            return redirect("tradestudy:validation-detail", job.pk)
    return _validation_page(request, job, attach_form=form)
