"""The requirements pages: the dashboard (status counts and a filterable list), the
traceability matrix, each requirement's evidence chain, and the actions that add evidence
(attach a run, run a scenario). Function views; every page needs a login."""

from __future__ import annotations

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db.models import Q
from django.shortcuts import get_object_or_404, redirect, render
from django.views.decorators.http import require_POST

from requirements_db import interchange
from requirements_db.choices import VerificationStatus
from requirements_db.forms import AttachRunForm, RequirementFilterForm, RequirementImportForm
from requirements_db.history import acting_as
from requirements_db.models import Requirement, TestCase
from requirements_db.services import (
    all_requirement_statuses,
    requirement_status,
    verify_scenarios,
    verify_with_run,
    verify_with_scenario,
)
from tradestudy.comparison import run_chart


@login_required
def dashboard(request, import_form=None):
    form = RequirementFilterForm(request.GET or None)
    statuses = all_requirement_statuses()
    counts = {status: 0 for status in VerificationStatus.values}
    for entry in statuses.values():
        counts[entry.status] += 1
    requirements = Requirement.objects.order_by("identifier").select_related("parent")
    data = form.cleaned_data if form.is_valid() else {}
    for name in ("category", "vmodel_level", "verification_method"):
        if data.get(name):
            requirements = requirements.filter(**{name: data[name]})
    if data.get("q"):
        q = data["q"]
        requirements = requirements.filter(
            Q(identifier__icontains=q) | Q(title__icontains=q) | Q(text__icontains=q)
        )
    rows = [(r, statuses[r.pk]) for r in requirements]
    if data.get("status"):
        rows = [(r, st) for r, st in rows if st.status == data["status"]]
    return render(
        request,
        "requirements_db/dashboard.html",
        {
            "form": form,
            "counts": [(s, VerificationStatus(s).label, n) for s, n in counts.items()],
            "rows": rows,
            "total": len(statuses),
            "scenario_cases": TestCase.objects.exclude(scenario="").count(),
            "import_form": import_form or RequirementImportForm(),
        },
        status=400 if import_form is not None else 200,
    )


@login_required
@require_POST
def import_requirements(request):
    """Create or update requirements, test legs and test cases from a CSV or ReqIF file, all
    or nothing; a bad file's line or element is named next to the file field."""
    form = RequirementImportForm(request.POST, request.FILES)
    if form.is_valid():
        file_format = form.cleaned_data["file_format"] or form.guessed
        try:
            counts = interchange.import_text(form.text, file_format, user=request.user)
        except interchange.RequirementSetError as exc:
            form.add_error("file", str(exc))
        else:
            summary = ", ".join(f"{key} {value}" for key, value in counts.items())
            messages.success(request, f"imported: {summary}")
            return redirect("requirements_db:dashboard")
    return dashboard(request, import_form=form)


@login_required
def matrix(request):
    statuses = all_requirement_statuses()
    cases = {}
    for entry in statuses.values():
        for case in entry.cases:
            cases[case.test_case.pk] = case
    columns = sorted(cases.values(), key=lambda c: c.test_case.identifier)
    rows = []
    for entry in sorted(statuses.values(), key=lambda e: e.requirement.identifier):
        linked = {c.test_case.pk for c in entry.cases}
        rows.append(
            {
                "requirement": entry.requirement,
                "status": entry.status,
                "cells": [c.status if c.test_case.pk in linked else None for c in columns],
            }
        )
    return render(request, "requirements_db/matrix.html", {"columns": columns, "rows": rows})


def _chain(status_, forms_by_case):
    """The evidence chain of a requirement, with the chart and attach form of each case."""
    cases = []
    for case in status_.cases:
        verification = case.verification
        chart = None
        if verification is not None and verification.run_id:
            run = verification.run
            parts = list(run.series.values_list("part", flat=True))
            part = case.test_case.test if case.test_case.test in parts else (parts or [None])[0]
            if part:
                chart = run_chart(run, part, chart_id=f"chart-case-{case.test_case.pk}")
        cases.append(
            {
                "evidence": case,
                "verification": verification,
                "chart": chart,
                "form": forms_by_case.get(case.test_case.pk),
            }
        )
    return cases


def _detail(request, requirement, bound_form=None):
    status_ = requirement_status(requirement)
    forms_by_case = {}
    for case in status_.cases:
        if case.test_case.is_measurable:
            if bound_form is not None and bound_form.test_case.pk == case.test_case.pk:
                forms_by_case[case.test_case.pk] = bound_form
            else:
                forms_by_case[case.test_case.pk] = AttachRunForm(case.test_case)
    cases = _chain(status_, forms_by_case)
    return render(
        request,
        "requirements_db/requirement_detail.html",
        {
            "requirement": requirement,
            "status": status_,
            "cases": cases,
            "charts": [c["chart"] for c in cases if c["chart"]],
            "children": status_.children,
        },
        status=400 if bound_form is not None else 200,
    )


@login_required
def requirement_detail(request, pk):
    return _detail(request, get_object_or_404(Requirement.objects.select_related("parent"), pk=pk))


def _back(request, fallback):
    target = request.POST.get("next", "")
    return redirect(target if target.startswith("/") and not target.startswith("//") else fallback)


@login_required
@require_POST
def attach_run(request, pk, requirement_pk):
    """Attach a run to a test case; the verdict is computed from the test case's criterion."""
    test_case = get_object_or_404(TestCase, pk=pk)
    requirement = get_object_or_404(Requirement, pk=requirement_pk)
    form = AttachRunForm(test_case, request.POST)
    if form.is_valid():
        try:
            with acting_as(request.user):
                verification = verify_with_run(
                    test_case,
                    form.cleaned_data["run"],
                    user=request.user,
                    note=form.cleaned_data["note"],
                )
        except ValidationError as exc:
            for field, errors in exc.message_dict.items():
                form.add_error("run" if field not in form.fields else field, errors)
        else:
            measured = f"measured {verification.measured_value:g}"
            messages.success(
                request,
                f"{test_case.identifier}: {verification.verdict} "
                f"({verification.criterion_text}, {measured})",
            )
            return redirect("requirements_db:requirement-detail", requirement.pk)
    return _detail(request, requirement, bound_form=form)


@login_required
@require_POST
def run_scenario(request, pk):
    """Run the scenario a test case names and store the verdict."""
    test_case = get_object_or_404(TestCase, pk=pk)
    try:
        verification = verify_with_scenario(test_case, user=request.user)
    except ValidationError as exc:
        messages.error(request, "; ".join(m for ms in exc.message_dict.values() for m in ms))
    else:
        messages.success(
            request, f"{test_case.identifier}: scenario {test_case.scenario} {verification.verdict}"
        )
    return _back(request, "requirements_db:dashboard")


@login_required
@require_POST
def run_all_scenarios(request):
    """Run every test case's scenario whose evidence is missing or out of date."""
    made = verify_scenarios(user=request.user)
    failed = sum(v.verdict == "failed" for v in made)
    messages.success(
        request, f"{len(made)} scenario{'s' if len(made) != 1 else ''} run, {failed} failed"
    )
    return redirect("requirements_db:dashboard")
