"""The requirements pages: the dashboard (status counts and a filterable list, and each
project's design of record), the traceability matrix, each requirement's evidence chain, and the
actions that add evidence (attach a run, run a scenario) or choose the design of record.
Function views; every page needs a login, shows only the requirements and evidence of the
user's projects (another project's requirement is a 404), adds evidence only for an editor of
the test case's project and lets only an owner choose the design of record (a 403 otherwise).

Statuses are those of each project's design of record (requirements_db.status); a project
without one shows the newest evidence of any architecture, and every page says which."""

from __future__ import annotations

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.core.exceptions import PermissionDenied, ValidationError
from django.db.models import Q
from django.http import Http404
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.projects import services as project_services
from evstudy.projects.models import Project
from evstudy.web.roles import editor_somewhere, may_create, may_edit
from requirements_db import display, interchange
from requirements_db.choices import Verdict, VerificationStatus
from requirements_db.forms import (
    AttachRunForm,
    DesignOfRecordForm,
    RequirementFilterForm,
    RequirementImportForm,
)
from requirements_db.history import acting_as
from requirements_db.models import Requirement, TestCase, Verification
from requirements_db.status import design_of_record_statuses, requirement_status
from requirements_db.verification import verify_scenarios, verify_with_run, verify_with_scenario
from tradestudy.comparison import run_chart


def _requirements(request, project=None):
    """The requirements the user sees (of one of the user's projects if given)."""
    requirements = access.visible(Requirement.objects.all(), request.user)
    return requirements.filter(project=project) if project is not None else requirements


def _test_cases(request, project=None, role=access.READ):
    cases = access.visible(TestCase.objects.all(), request.user, role)
    return cases.filter(leg__project=project) if project is not None else cases


def report_verdict(request, verification: Verification, text: str) -> None:
    """A banner for new evidence: a success for a pass, a warning for a failed verdict."""
    level = messages.success if verification.verdict == Verdict.PASSED else messages.warning
    level(request, text)


def _designs(request, projects, bound_form=None) -> list[dict]:
    """Each project's design of record, with the form choosing it for an owner (``bound_form``:
    the refused one, with its errors)."""
    designs = []
    for project in projects:
        form = None
        if access.has_role(request.user, project.pk, access.MANAGE):
            if bound_form is not None and bound_form.project.pk == project.pk:
                form = bound_form
            else:
                form = DesignOfRecordForm(project)
        designs.append({"project": project, "form": form, "read_only": form is None})
    return designs


@login_required
def dashboard(request, import_form=None, design_form=None):
    form = RequirementFilterForm(request.GET or None, user=request.user)
    # a filter the API would refuse (an unknown status, another's project) is named on its field
    refused_filter = form.is_bound and not form.is_valid()
    data = {} if refused_filter or not form.is_bound else form.cleaned_data
    project = data.get("project")
    statuses = design_of_record_statuses(_requirements(request, project))
    shown_projects = (
        access.projects_for(request.user)
        if project is None
        else Project.objects.filter(pk=project.pk)
    )
    counts = {status: 0 for status in VerificationStatus.values}
    for entry in statuses.values():
        counts[entry.status] += 1
    requirements = (
        _requirements(request, project).order_by("identifier").select_related("parent", "project")
    )
    for name in ("category", "vmodel_level", "verification_method"):
        if data.get(name):
            requirements = requirements.filter(**{name: data[name]})
    if data.get("q"):
        q = data["q"]
        requirements = requirements.filter(
            Q(identifier__icontains=q) | Q(title__icontains=q) | Q(text__icontains=q)
        )
    rows = [(r, statuses[r.pk]) for r in requirements if r.pk in statuses]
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
            "project": project,
            "several_projects": form.fields["project"].queryset.count() > 1,
            "scenario_cases": _test_cases(request, project, access.WRITE)
            .exclude(scenario="")
            .count(),
            "may_run_scenarios": access.has_role(request.user, project.pk, access.WRITE)
            if project is not None
            else may_create(request.user),
            "import_form": import_form or RequirementImportForm(user=request.user),
            "designs": _designs(
                request,
                shown_projects.distinct().select_related("design_of_record").order_by("name"),
                design_form,
            ),
            "design_back": reverse("requirements_db:dashboard")
            + (f"?project={project.pk}" if project is not None else ""),
        },
        status=400 if refused_filter or import_form is not None or design_form is not None else 200,
    )


@login_required
@require_POST
def choose_design_of_record(request, pk):
    """An owner chooses the project's design of record among its architectures (or none)."""
    project = get_object_or_404(access.projects_for(request.user).distinct(), pk=pk)
    access.require(request.user, project.pk, access.MANAGE, "choosing the design of record")
    form = DesignOfRecordForm(project, request.POST)
    if form.is_valid():
        architecture = form.cleaned_data["design_of_record"]
        try:
            project_services.choose_design_of_record(project, architecture)
        except ValidationError as exc:
            form.add_error("design_of_record", exc.message_dict["design_of_record"])
        else:
            chosen = architecture.name if architecture is not None else "none"
            messages.success(request, f"{project.name}: design of record {chosen}")
            return _back(request, f"{reverse('requirements_db:dashboard')}?project={project.pk}")
    project.refresh_from_db()
    return dashboard(request, design_form=form)


@login_required
@require_POST
@editor_somewhere
def import_requirements(request):
    """Create or update requirements, test legs and test cases from a CSV or ReqIF file, all
    or nothing, in the chosen project; a bad file's line or element is named next to the file
    field."""
    form = RequirementImportForm(request.POST, request.FILES, user=request.user)
    if form.is_valid():
        file_format = form.cleaned_data["file_format"] or form.guessed
        try:
            counts = interchange.import_text(
                form.text,
                file_format,
                user=request.user,
                project=form.cleaned_data["project"].pk,
            )
        except interchange.RequirementSetError as exc:
            form.add_error("file", str(exc))
        else:
            summary = ", ".join(f"{key} {value}" for key, value in counts.items())
            messages.success(request, f"imported: {summary}")
            return redirect("requirements_db:dashboard")
    return dashboard(request, import_form=form)


@login_required
def matrix(request):
    statuses = design_of_record_statuses(_requirements(request))
    shown = set(_test_cases(request).values_list("pk", flat=True))
    cases = {}
    for entry in statuses.values():
        for case in entry.cases:
            if case.test_case.pk in shown:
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
    projects = (
        access.projects_for(request.user)
        .filter(pk__in={entry.requirement.project_id for entry in statuses.values()})
        .distinct()
        .select_related("design_of_record")
        .order_by("name")
    )
    return render(
        request,
        "requirements_db/matrix.html",
        {"columns": columns, "rows": rows, "designs": [{"project": p} for p in projects]},
    )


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
    design = requirement.project.design_of_record
    status_ = requirement_status(requirement, architecture=design)
    # a test case or child requirement of a project the user is not in stays out of sight
    shown_cases = set(_test_cases(request).values_list("pk", flat=True))
    status_.cases = [c for c in status_.cases if c.test_case.pk in shown_cases]
    shown_children = set(
        _requirements(request)
        .filter(pk__in=[c.requirement.pk for c in status_.children])
        .values_list("pk", flat=True)
    )
    status_.children = [c for c in status_.children if c.requirement.pk in shown_children]
    parent = requirement.parent
    if parent is not None and not _requirements(request).filter(pk=parent.pk).exists():
        parent = None
    editable = {c.test_case.pk for c in status_.cases if may_edit(request.user, c.test_case)}
    sweep_points = request.GET.get("sweep_points") == "1"
    forms_by_case = {}
    for case in status_.cases:
        if case.test_case.is_measurable and case.test_case.pk in editable:
            if bound_form is not None and bound_form.test_case.pk == case.test_case.pk:
                forms_by_case[case.test_case.pk] = bound_form
            else:
                forms_by_case[case.test_case.pk] = AttachRunForm(
                    case.test_case, include_sweep_points=sweep_points
                )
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
            "parent": parent,
            "editable": editable,
            "design_of_record": design,
            "sweep_points": sweep_points,
        },
        status=400 if bound_form is not None else 200,
    )


def _requirement(request, pk):
    requirements = _requirements(request).select_related("parent", "project")
    return get_object_or_404(requirements, pk=pk)


def _test_case(request, pk, what):
    """The test case ``pk`` if the user sees it (else 404) and is an editor of its project
    (else 403)."""
    test_case = get_object_or_404(_test_cases(request).select_related("leg"), pk=pk)
    access.require_object(request.user, test_case, access.WRITE, what)
    return test_case


@login_required
def requirement_detail(request, pk):
    return _detail(request, _requirement(request, pk))


def _back(request, fallback):
    target = request.POST.get("next", "")
    return redirect(target if target.startswith("/") and not target.startswith("//") else fallback)


@login_required
@require_POST
def attach_run(request, pk, requirement_pk):
    """Attach a run to a test case; the verdict is computed from the test case's criterion."""
    requirement = _requirement(request, requirement_pk)
    test_case = _test_case(request, pk, "attaching evidence")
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
            design = requirement.project.design_of_record
            elsewhere = (
                f"; the status shown is the design of record's, {design.name}"
                if design is not None and design.pk != verification.architecture_id
                else ""
            )
            report_verdict(
                request,
                verification,
                f"{test_case.identifier}: {verification.get_verdict_display()} on "
                f"{verification.architecture.name} ({display.criterion_of(verification)}, "
                f"measured {display.measured(verification)}){elsewhere}",
            )
            return redirect("requirements_db:requirement-detail", requirement.pk)
    return _detail(request, requirement, bound_form=form)


@login_required
@require_POST
def run_scenario(request, pk):
    """Run the scenario a test case names and store the verdict."""
    test_case = _test_case(request, pk, "running its scenario")
    try:
        verification = verify_with_scenario(test_case, user=request.user)
    except ValidationError as exc:
        messages.error(request, "; ".join(m for ms in exc.message_dict.values() for m in ms))
    else:
        report_verdict(
            request,
            verification,
            f"{test_case.identifier}: {verification.get_verdict_display()} "
            f"(scenario {test_case.scenario})",
        )
    return _back(request, "requirements_db:dashboard")


@login_required
@require_POST
def run_all_scenarios(request):
    """Run every test case's scenario whose evidence is missing or out of date, in the projects
    where the user is an editor (or in the one project the dashboard shows)."""
    project = request.POST.get("project") or None
    if project is not None:
        if not project.isdigit() or access.role_in(request.user, int(project)) is None:
            raise Http404("no such project among yours")
        access.require(request.user, int(project), access.WRITE, "running its scenarios")
    elif not may_create(request.user):
        raise PermissionDenied("running scenarios needs the editor role in a project")
    cases = _test_cases(request, role=access.WRITE)
    if project is not None:
        cases = cases.filter(leg__project_id=int(project))
    made = verify_scenarios(user=request.user, test_cases=cases)
    failed = sum(v.verdict == Verdict.FAILED for v in made)
    level = messages.warning if failed else messages.success
    level(request, f"{len(made)} scenario{'s' if len(made) != 1 else ''} run, {failed} failed")
    if project is not None:
        return redirect(f"{reverse('requirements_db:dashboard')}?project={project}")
    return redirect("requirements_db:dashboard")
