"""The calibration pages: the list, a new calibration, a calibration's fit."""

from __future__ import annotations

import re

from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db import transaction
from django.shortcuts import get_object_or_404, redirect, render
from django.template.defaultfilters import pluralize
from django.urls import reverse

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere
from simcore.logdata import LOG_SIGNALS
from tradestudy.calibration import services as calibration_services
from tradestudy.calibration.forms import CalibrationForm, MeasuredTargetFormSet
from tradestudy.choices import strategy_label
from tradestudy.formatting import (
    exact,
    figure_definition,
    figure_heading,
    fit_ending,
    number,
    quantity,
    spec_path_label,
)
from tradestudy.models import CalibrationJob
from tradestudy.validation import services as validation_services
from tradestudy.validation.views import SIGNAL_TITLES, signal_unit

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


def fit_summary(results: dict) -> str:
    """How the fit went, in words: its cost before and after, its size, how it ended."""
    if not results:
        return ""
    ending = fit_ending(results.get("message", ""), results.get("success"))
    residuals, simulations = results.get("n_residuals"), results.get("n_simulations")
    return (
        f"Cost {number(results.get('cost_before'))} before, {number(results.get('cost_after'))} "
        f"after ({residuals} residual{pluralize(residuals)}, {simulations} "
        f"simulation{pluralize(simulations)}); {ending}."
    )


def target_row(target: dict) -> dict:
    """One target of the fit: what it is, and its fit before and after, each value with its
    figure's decimals and unit (a logged drive: each signal's rms error)."""
    before = number(target.get("rms_normalised_before"))
    after = number(target.get("rms_normalised_after"))
    if "log" in target:
        signals = [
            f"{SIGNAL_TITLES.get(name, name)}: rms error {number(fit.get('rms_error_before'))} → "
            f"{quantity(fit.get('rms_error_after'), signal_unit(LOG_SIGNALS.get(name, '')))}"
            for name, fit in (target.get("signals") or {}).items()
        ]
        label = f"Logged drive {target['log']}"
        return {"label": label, "before": before, "after": after, "signals": signals}
    if "parameter" in target:
        label = f"Prior on {spec_path_label(target['parameter'])}"
        decimals, unit = None, ""
    else:
        definition = figure_definition(target.get("test", ""), target.get("metric", ""))
        label = figure_heading(target.get("test", ""), target.get("metric", ""))
        decimals, unit = definition.decimals, definition.unit
        if target.get("strategy"):
            label += f", {strategy_label(target['strategy'])}"
        if target.get("regen") is not None:
            label += f", regen {'on' if target['regen'] else 'off'}"
        if target.get("relative_to"):
            label += f", saving over {target['relative_to']}"
            decimals, unit = 1, "%"
    measured = quantity(target.get("value"), unit, decimals)
    if target.get("sigma"):
        measured += f" (± {number(target['sigma'], decimals)})"
    simulated_before = number(target.get("simulated_before"), decimals)
    simulated_after = quantity(target.get("simulated_after"), unit, decimals)
    detail = f"measured {measured}; simulated {simulated_before} → {simulated_after}"
    return {"label": label, "before": before, "after": after, "detail": detail}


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
            "label": spec_path_label(p),
            "initial": exact((results.get("initial") or {}).get(p)),
            "fitted": number((results.get("fitted") or {}).get(p)),
            "sigma": number((results.get("sigma") or {}).get(p)),
            "at_bound": (results.get("at_bound") or {}).get(p),
        }
        for p in parameters
    ]
    correlation = [
        (spec_path_label(p), [number(v, 3) for v in row])
        for p, row in zip(parameters, results.get("correlation") or [], strict=False)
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
            "parameters": [spec_path_label(p) for p in parameters],
            "correlation": correlation,
            "targets": [target_row(t) for t in results.get("targets") or []],
            "fit": fit_summary(results),
            "compare_url": compare_url,
            "api_url": reverse("api:calibration-detail", args=[job.pk]),
        },
    )
