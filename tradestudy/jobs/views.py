"""The page of one simulation run."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.shortcuts import get_object_or_404, render

from evstudy.projects import access
from tradestudy.comparison import (
    run_chart,
)
from tradestudy.models import Run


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
