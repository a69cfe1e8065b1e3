"""The trade-study pages: architecture comparison and builder, studies with live progress, a
run, and the risk and trade-off matrices. Function views; every page needs a login, shows only
the objects of the user's projects (another project's page is a 404) and takes an action only
from an editor of the project concerned (a 403 otherwise)."""

from __future__ import annotations

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.db import transaction
from django.http import Http404
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse
from django.utils import timezone
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from tradestudy.analysis_forms import FastsimImportForm
from tradestudy.choices import RunStatus
from tradestudy.comparison import (
    comparison,
    missing_combinations,
    run_chart,
    runs_by_architecture,
)
from tradestudy.forms import ArchitectureForm, CompareForm, RunMissingForm, StudyForm
from tradestudy.models import RiskMatrix, RiskRating, Run, Study, TradeOffMatrix
from tradestudy.risk.services import risk_summary, trade_off_summary
from tradestudy.studies import services as study_services


@login_required
def compare(request):
    form = CompareForm(request.GET or None, user=request.user)
    context = {"form": form}
    if form.is_valid():
        architectures = list(
            form.cleaned_data["architectures"].select_related(
                "body", "battery", "front_drive_unit", "rear_drive_unit", "project"
            )
        )
        context.update(comparison(architectures, form.cleaned_data["cycle"]))
        context["cycle"] = form.cleaned_data["cycle"]
        projects = {a.project_id for a in architectures}
        context["may_run_missing"] = len(projects) == 1 and may_edit(request.user, architectures[0])
        context["several_projects"] = len(projects) > 1
    return render(request, "tradestudy/compare.html", context)


@login_required
@require_POST
def run_missing(request):
    """Submit, as one study, the runs the comparison of these architectures lacks (they must
    be of one project, where the user is an editor)."""
    form = RunMissingForm(request.POST)
    if not form.is_valid():
        messages.error(request, "choose the architectures to run")
        return redirect("tradestudy:compare")
    chosen = form.cleaned_data["architectures"]
    architectures = list(access.visible(chosen, request.user).order_by("name"))
    if len(architectures) != len(chosen):
        raise Http404("no such architecture in your projects")
    try:
        project_id = access.target_project(request.user, related=architectures)
    except access.ProjectChoiceError as exc:
        messages.error(request, f"the missing runs form one study, in one project: {exc}")
        return redirect(_compare_url(architectures))
    missing = missing_combinations(runs_by_architecture(architectures))
    if not missing:
        messages.info(request, "every figure of the comparison is there already")
        return redirect(_compare_url(architectures))
    with transaction.atomic():
        study = Study(
            project_id=project_id,
            name=f"Comparison figures {timezone.now():%Y-%m-%d %H:%M:%S.%f}",
            description="Runs the comparison page was missing.",
            tests=sorted({test for _, test, _, _ in missing}),
            strategies=sorted({s for _, _, s, _ in missing if s}),
            regen_options=sorted({r for _, _, _, r in missing if r is not None}),
            created_by=request.user,
        )
        study.full_clean()
        study.save()
        study.architectures.set(architectures)
        study_services.submit_study(study, user=request.user, combinations=missing)
    return redirect("tradestudy:study-detail", study.uuid)


def _compare_url(architectures) -> str:
    query = "&".join(f"architectures={a.pk}" for a in architectures)
    return f"{reverse('tradestudy:compare')}?{query}"


@login_required
@editor_somewhere
def architecture_new(request):
    form = ArchitectureForm(request.POST or None, user=request.user)
    if request.method == "POST" and form.is_valid():
        with transaction.atomic():
            architecture = form.save()
            tests = form.cleaned_data["tests"]
            if not tests:
                messages.success(request, f"architecture {architecture.name} created")
                return redirect(
                    f"{reverse('tradestudy:study-new')}?architectures={architecture.pk}"
                )
            study = Study(
                project=architecture.project,
                name=f"{architecture.name}: {', '.join(tests)}"[:150]
                + f" {timezone.now():%Y%m%d-%H%M%S}",
                description=f"Submitted with the new architecture {architecture.name}.",
                tests=list(tests),
                created_by=request.user,
            )
            study.full_clean()
            study.save()
            study.architectures.set([architecture])
            study_services.submit_study(study, user=request.user)
        messages.success(request, f"architecture {architecture.name} created; study submitted")
        return redirect("tradestudy:study-detail", study.uuid)
    return render(
        request,
        "tradestudy/architecture_form.html",
        {"form": form, "fastsim_form": FastsimImportForm(user=request.user)},
    )


@login_required
def study_list(request):
    studies = (
        access.visible(Study.objects.all(), request.user)
        .order_by("-created_at")
        .select_related("project")
        .prefetch_related("architectures")
    )
    return render(request, "tradestudy/study_list.html", {"studies": studies})


@login_required
@editor_somewhere
def study_new(request):
    if request.method == "POST":
        form = StudyForm(request.POST, user=request.user)
        if form.is_valid():
            with transaction.atomic():
                study = form.save(commit=False)
                study.created_by = request.user
                study.save()
                form.save_m2m()
                study_services.submit_study(study, user=request.user)
            return redirect("tradestudy:study-detail", study.uuid)
    else:
        form = StudyForm(
            initial={"architectures": request.GET.getlist("architectures")}, user=request.user
        )
    return render(request, "tradestudy/study_form.html", {"form": form})


@login_required
def study_detail(request, uuid):
    study = get_object_or_404(
        access.visible(Study.objects.select_related("project"), request.user), uuid=uuid
    )
    runs = list(
        study.runs.select_related("architecture")
        .defer("spec", "results")
        .order_by("architecture__name", "test", "strategy", "regen")
    )
    counts = {status: 0 for status in RunStatus.values}
    for run in runs:
        counts[run.status] += 1
    architectures = list(study.architectures.order_by("name"))
    return render(
        request,
        "tradestudy/study_detail.html",
        {
            "study": study,
            "runs": runs,
            "counts": counts,
            "api_url": reverse("api:study-detail", args=[study.uuid]),
            "compare_url": _compare_url(architectures) if 2 <= len(architectures) <= 5 else "",
        },
    )


@login_required
def run_detail(request, pk):
    run = get_object_or_404(
        access.visible(Run.objects.select_related("architecture__project", "study"), request.user),
        pk=pk,
    )
    parts = list(run.series.values_list("part", flat=True))
    charts = []
    part = request.GET.get("part") if request.GET.get("part") in parts else None
    if parts:
        charts = [run_chart(run, part or parts[0])]
    results = run.results if isinstance(run.results, dict) else {}
    flat = [(k, v) for k, v in results.items() if not isinstance(v, dict)]
    return render(
        request,
        "tradestudy/run_detail.html",
        {"run": run, "charts": charts, "figures": flat, "parts": parts},
    )


@login_required
def risk_list(request):
    return render(
        request,
        "tradestudy/risk_list.html",
        {
            "risk_matrices": access.visible(
                RiskMatrix.objects.select_related("project"), request.user
            ),
            "trade_off_matrices": access.visible(
                TradeOffMatrix.objects.select_related("project"), request.user
            ),
        },
    )


@login_required
def risk_detail(request, pk):
    matrix = get_object_or_404(
        access.visible(RiskMatrix.objects.select_related("project"), request.user), pk=pk
    )
    summary = risk_summary(matrix)
    ratings = {
        (r.risk_case_id, r.architecture_id): r
        for r in RiskRating.objects.filter(risk_case__matrix=matrix)
    }
    rows = [
        {"case": case, "cells": [ratings.get((case.id, a.id)) for a in summary.architectures]}
        for case in matrix.risk_cases.all()
    ]
    ranks = {r.architecture: r.rank for r in summary.ranking}
    return render(
        request,
        "tradestudy/risk_detail.html",
        {
            "matrix": matrix,
            "summary": summary,
            "rows": rows,
            "totals": [(a, summary.totals.get(a), ranks.get(a)) for a in summary.architectures],
        },
    )


@login_required
def trade_off_detail(request, pk):
    matrix = get_object_or_404(
        access.visible(TradeOffMatrix.objects.select_related("project"), request.user), pk=pk
    )
    summary = trade_off_summary(matrix)
    result = summary.result
    rows = []
    for criterion in summary.criteria:
        raw = summary.raw[criterion.name]
        normalised = result.normalised[criterion.name] if result else {}
        rows.append(
            {
                "criterion": criterion,
                "cells": [(raw.get(a), normalised.get(a)) for a in summary.architectures],
            }
        )
    ranks = {r.architecture: r.rank for r in result.ranking} if result else {}
    totals = [
        (a, result.totals.get(a) if result else None, ranks.get(a)) for a in summary.architectures
    ]
    return render(
        request,
        "tradestudy/trade_off_detail.html",
        {
            "matrix": matrix,
            "summary": summary,
            "rows": rows,
            "totals": totals,
            "best": result.best if result else None,
            "weight_sum": sum(c.weight for c in summary.criteria),
        },
    )
