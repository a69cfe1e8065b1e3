"""The drive-cycle pages: the library's cycles (built-in and uploaded) with a CSV upload, and a
cycle's trace with a form that runs an architecture on it."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.db import transaction
from django.shortcuts import get_object_or_404, redirect, render
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from simcore.units import MPS_TO_MPH
from tradestudy.choices import CYCLE_TEST
from tradestudy.jobs import runs as run_jobs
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


def _cycle_page(request, cycle, form=None, status=200):
    runs = access.visible(
        Run.objects.filter(cycle=cycle).select_related("architecture"), request.user
    ).order_by("-created_at")[:50]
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
