"""The study pages: the list, a new study, a study with its runs' live progress and figures."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere
from tradestudy.architectures.views import compare_url
from tradestudy.choices import RunStatus, strategy_label
from tradestudy.figures import spec_regen, spec_strategy
from tradestudy.formatting import RUN_FIGURES, figure_heading, number, test_label
from tradestudy.jobs.views import run_test_label
from tradestudy.models import Run, Study
from tradestudy.studies import headlines
from tradestudy.studies import services as study_services
from tradestudy.studies.forms import StudyForm

WALL_TIME = RUN_FIGURES["wall_time_s"]


@login_required
def study_list(request):
    studies = list(
        access.visible(Study.objects.all(), request.user)
        .order_by("-created_at")
        .select_related("project")
        .prefetch_related("architectures")
    )
    for study in studies:
        study.test_labels = [test_label(test) for test in study.tests]
    return render(request, "tradestudy/study_list.html", {"studies": studies})


@login_required
@editor_somewhere
def study_new(request):
    if request.method == "POST":
        form = StudyForm(request.POST, user=request.user)
        if form.is_valid():
            data = form.cleaned_data
            study = study_services.create_study(
                project_id=form.instance.project_id,
                name=data["name"],
                architectures=data["architectures"],
                tests=form.instance.tests,
                strategies=form.instance.strategies,
                regen_options=form.instance.regen_options,
                description=data.get("description", ""),
                user=request.user,
            )
            return redirect("tradestudy:study-detail", study.uuid)
    else:
        form = StudyForm(
            initial={"architectures": request.GET.getlist("architectures")}, user=request.user
        )
    status = 400 if request.method == "POST" else 200
    return render(request, "tradestudy/study_form.html", {"form": form}, status=status)


@login_required
def study_detail(request, uuid):
    study = get_object_or_404(
        access.visible(Study.objects.select_related("project"), request.user), uuid=uuid
    )
    runs = list(
        study.runs.select_related("architecture")
        .defer("cycle_trace")
        .order_by("architecture__name", "test", "strategy", "regen")
    )
    counts = {status: 0 for status in RunStatus.values}
    for run in runs:
        counts[run.status] += 1
    columns = headlines.columns(study.tests)
    architectures = list(study.architectures.order_by("name"))
    return render(
        request,
        "tradestudy/study_detail.html",
        {
            "study": study,
            "runs": [run_row(run, columns) for run in runs],
            "counts": [(status, label, counts[status]) for status, label in RunStatus.choices],
            "columns": columns,
            "wall_time": WALL_TIME,
            "wall_time_heading": figure_heading("", WALL_TIME.key),
            "status_labels": dict(RunStatus.choices),
            "api_url": reverse("api:study-detail", args=[study.uuid]),
            "compare_url": compare_url(architectures) if 2 <= len(architectures) <= 5 else "",
        },
    )


def run_row(run: Run, columns: list[headlines.Column]) -> dict:
    """One row of the study's table: the run's settings, state and headline figures (a blank
    cell where its test has no such figure)."""
    strategy = run.strategy or spec_strategy(run.spec)
    regen = spec_regen(run.spec) if run.regen is None else run.regen
    own = headlines.values(run, columns)
    return {
        "run": run,
        "test": run_test_label(run),
        "strategy": strategy,
        "strategy_label": strategy_label(strategy),
        "regen": "on" if regen else "off",
        "spec_own": {"strategy": not run.strategy, "regen": run.regen is None},
        "figures": [
            {
                "column": column,
                "value": own.get(column.key),
                "text": number(own.get(column.key), column.figure.decimals)
                if column.key in own
                else "",
            }
            for column in columns
        ],
        "wall_time": number(run.wall_time_s, WALL_TIME.decimals),
    }
