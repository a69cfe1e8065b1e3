"""The drive-cycle pages: the library's cycles (built-in and uploaded) with a CSV upload, and a
cycle's trace with a form that runs an architecture on it."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.db import transaction
from django.db.models import Q
from django.shortcuts import get_object_or_404, redirect, render
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from simcore.procedures import ALL, PROCEDURES
from simcore.units import MPS_TO_MPH
from tradestudy.choices import CYCLE_TEST
from tradestudy.comparison import ENERGY_KEY
from tradestudy.figures import holds, part_results
from tradestudy.formatting import figure_definition, number, test_label
from tradestudy.jobs import runs as run_jobs
from tradestudy.library.cycles import shipped_test
from tradestudy.library.forms import CycleRunForm, CycleUploadForm
from tradestudy.models import DriveCycle, Run


def _visible(request):
    return access.visible(DriveCycle.objects.select_related("project"), request.user)


@login_required
@editor_somewhere
def cycle_list(request):
    form = CycleUploadForm(request.POST or None, request.FILES or None, user=request.user)
    if request.method == "POST" and form.is_valid():
        cycle = form.save()
        return redirect("tradestudy:cycle-detail", cycle.pk)
    context = {"cycles": _visible(request).order_by("name"), "form": form}
    status = 400 if request.method == "POST" else 200
    return render(request, "tradestudy/cycle_list.html", context, status=status)


RUNS_SHOWN = 50


def cycle_runs(request, cycle: DriveCycle) -> tuple[list[dict], int, str | None]:
    """The runs on ``cycle`` the user sees, newest first (at most RUNS_SHOWN), how many there
    are, and the shipped test whose trace the cycle is: a run of that test (or of a test made
    of it: the range, all tests) simulated this same trace, so it is a run on the cycle."""
    test = shipped_test(cycle)
    on_cycle = Q(cycle=cycle)
    if test is not None:
        holding = [t for t in (*PROCEDURES.names(), ALL) if holds(t, test)]
        on_cycle |= Q(test__in=holding)
    runs = access.visible(
        Run.objects.filter(on_cycle).select_related("architecture").defer("spec", "cycle_trace"),
        request.user,
    ).order_by("-created_at")
    part = test or CYCLE_TEST
    rows = []
    for run in runs[:RUNS_SHOWN]:
        results = part_results(run, CYCLE_TEST if run.test == CYCLE_TEST else part) or {}
        rows.append(
            {
                "run": run,
                "test": "this library cycle" if run.test == CYCLE_TEST else test_label(run.test),
                "sweep_point": run.sweep_id is not None,
                "energy": figure_number(part, ENERGY_KEY, results.get(ENERGY_KEY)),
                "mpge": figure_number(part, "mpge", results.get("mpge")),
            }
        )
    return rows, runs.count(), test


def figure_number(test: str, key: str, value) -> str:
    return number(value, figure_definition(test, key).decimals)


def _cycle_page(request, cycle, form=None, status=200):
    runs, run_count, test = cycle_runs(request, cycle)
    chart = {
        "id": "chart-cycle",
        "title": f"{cycle.name}: speed trace",
        "traces": [
            {
                "type": "scatter",
                "mode": "lines",
                "name": "speed",
                "x": cycle.time_s,
                "y": [round(v * MPS_TO_MPH, 4) for v in cycle.speed_mps],
            }
        ],
        "layout": {
            "xaxis": {"title": {"text": "time (s)"}},
            "yaxis": {"title": {"text": "speed (mph)"}},
        },
    }
    may_run = access.projects_for(request.user, access.WRITE).exists() and (
        cycle.project_id is None or may_edit(request.user, cycle)
    )
    context = {
        "cycle": cycle,
        "charts": [chart],
        "runs": runs,
        "run_count": run_count,
        "shipped_test": test,
        "form": form or CycleRunForm(user=request.user, cycle=cycle),
        "may_run": may_run,
    }
    return render(request, "tradestudy/cycle_detail.html", context, status=status)


@login_required
def cycle_detail(request, pk):
    return _cycle_page(request, get_object_or_404(_visible(request), pk=pk))


@login_required
@require_POST
def cycle_run(request, pk):
    """Run the chosen architecture on the cycle; the run's page shows its progress."""
    cycle = get_object_or_404(_visible(request), pk=pk)
    form = CycleRunForm(request.POST, user=request.user, cycle=cycle)
    if not form.is_valid():
        return _cycle_page(request, cycle, form, status=400)
    data = form.cleaned_data
    with transaction.atomic():
        run = run_jobs.submit_run(
            data["architecture"],
            CYCLE_TEST,
            data["strategy"],
            data["regen"],
            user=request.user,
            cycle=cycle,
        )
    return redirect("tradestudy:run-detail", run.pk)
