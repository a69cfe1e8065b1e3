"""The calibration pages: the list, a new calibration, a calibration's fit."""

from __future__ import annotations

import re

from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db import transaction
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere
from tradestudy.calibration import services as calibration_services
from tradestudy.calibration.forms import CalibrationForm, MeasuredTargetFormSet
from tradestudy.models import CalibrationJob
from tradestudy.validation import services as validation_services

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
