"""The compliance matrix page: the requirements and test cases of the chosen architectures'
projects x those architectures, each cell the architecture's own figure judged on the test
case's criterion (requirements_db.compliance).

The architectures are chosen with a GET form among those the user sees
(``?architectures=1&architectures=2`` or ``?architectures=1,2``); without a choice the page
shows every architecture of the user's projects when there are at most ``DEFAULT_AT_MOST``,
else asks."""

from __future__ import annotations

from django import forms
from django.contrib.auth.decorators import login_required
from django.http import HttpRequest, HttpResponse, QueryDict
from django.shortcuts import render
from django.template.loader import render_to_string

from evstudy.projects import access
from evstudy.projects.forms import scope, with_project
from requirements_db.compliance import STALE, Compliance, compliance
from requirements_db.models import TestCase
from tradestudy.architectures.forms import chosen_ids
from tradestudy.models import Architecture

DEFAULT_AT_MOST = 6
# what an architecture's spec is read from, loaded with it
ARCHITECTURE_PARTS = ("project", "body", "battery", "front_drive_unit", "rear_drive_unit")


class ComplianceForm(forms.Form):
    architectures = forms.ModelMultipleChoiceField(
        queryset=Architecture.objects.select_related(*ARCHITECTURE_PARTS).order_by(
            "project__name", "name"
        ),
        widget=forms.CheckboxSelectMultiple,
        error_messages={"required": "choose at least one architecture"},
        help_text="the candidates, one column each",
    )

    def __init__(self, *args, user, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        scope(self.fields["architectures"], user, act=False, label=with_project(str, user))


@login_required
def compliance_matrix(request: HttpRequest) -> HttpResponse:
    visible = access.visible(Architecture.objects.all(), request.user)
    asked = "architectures" in request.GET or "chosen" in request.GET
    architectures: list[Architecture] = []
    if asked:
        data = QueryDict(mutable=True)
        data.setlist("architectures", chosen_ids(request.GET))
        form = ComplianceForm(data, user=request.user)
        if form.is_valid():
            architectures = list(form.cleaned_data["architectures"])
    else:
        everything = list(
            visible.select_related(*ARCHITECTURE_PARTS).order_by("project__name", "name")
        )
        if len(everything) <= DEFAULT_AT_MOST:
            architectures = everything
        form = ComplianceForm(
            initial={"architectures": [a.pk for a in architectures]}, user=request.user
        )
    projects = {a.project_id for a in architectures}
    test_cases = access.visible(TestCase.objects.all(), request.user).filter(
        leg__project__in=projects
    )
    matrix = compliance(test_cases, architectures) if architectures else None
    columns = []
    if matrix is not None:
        columns = [
            {"architecture": a, "summary": s}
            for a, s in zip(matrix.architectures, matrix.summaries, strict=True)
        ]
    return render(
        request,
        "requirements_db/compliance.html",
        {
            "form": form,
            "asked": asked,
            "matrix": matrix,
            "columns": columns,
            "several_projects": len(projects) > 1,
            "stale_notes": _stale_notes(matrix) if matrix is not None else [],
            "left_out": _left_out_phrases(matrix) if matrix is not None else [],
            "default_at_most": DEFAULT_AT_MOST,
            "api_query": ",".join(str(a.pk) for a in architectures),
        },
    )


def _stale_notes(matrix: Compliance) -> list[dict]:
    """Per architecture, each set of reasons its stale cells share, with their test cases and
    the dates of the runs: what a cell's tooltip says, readable without hovering."""
    notes: dict[tuple[int, tuple[str, ...]], dict] = {}
    for row in matrix.rows:
        for cell in row.cells:
            if cell.status != STALE:
                continue
            key = (cell.architecture.pk, cell.stale_reasons)
            note = notes.setdefault(
                key,
                {"architecture": cell.architecture, "reasons": cell.stale_reasons, "cases": []},
            )
            note["cases"].append({"test_case": row.test_case, "finished_at": cell.finished_at})
    return list(notes.values())


def _left_out_phrases(matrix: Compliance) -> list[str]:
    left_out = matrix.left_out

    def cases(n: int) -> str:
        return f"{n} test case{'' if n == 1 else 's'}"

    phrases = []
    if left_out.scenario:
        phrases.append(
            f"{cases(left_out.scenario)} judged by a PSC logic scenario (the controller's "
            "logic, the same for every architecture)"
        )
    if left_out.validation:
        phrases.append(
            f"{cases(left_out.validation)} judged on a model validation figure (NCCP, r)"
        )
    if left_out.no_criterion:
        phrases.append(f"{cases(left_out.no_criterion)} with no criterion on a simulated test")
    return phrases


def compliance_section(request: HttpRequest, architectures: list[Architecture]) -> str:
    """The compare page's and an architecture page's section: per criterion-bearing test case
    of their projects, the verdict on each architecture's own figure (registered into
    tradestudy.architectures.views by the app's ready())."""
    projects = {a.project_id for a in architectures}
    test_cases = access.visible(TestCase.objects.all(), request.user).filter(
        leg__project__in=projects
    )
    matrix = compliance(test_cases, architectures)
    if not matrix.rows:
        return ""
    query = ",".join(str(a.pk) for a in architectures)
    return render_to_string(
        "requirements_db/compliance_section.html",
        {"matrix": matrix, "single": len(architectures) == 1, "query": query},
        request=request,
    )
