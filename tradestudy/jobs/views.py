"""The page of one simulation run."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.shortcuts import get_object_or_404, render

from evstudy.projects import access
from tradestudy.comparison import (
    run_chart,
)
from tradestudy.figures import staleness
from tradestudy.library.part_views import operating_point_links
from tradestudy.models import Run


@login_required
def run_detail(request, pk):
    rows = Run.objects.select_related(
        "architecture__project",
        "architecture__body",
        "architecture__battery",
        "architecture__front_drive_unit",
        "architecture__rear_drive_unit",
        "study",
        "sweep",
    )
    run = get_object_or_404(access.visible(rows, request.user), pk=pk)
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
        {
            "run": run,
            "charts": charts,
            "figures": flat,
            "parts": parts,
            "unit_maps": operating_point_links(run, part or (parts[0] if parts else None)),
            "standing": run_standing(run),
        },
    )


def run_standing(run: Run) -> dict:
    """Whether the run's figures are its architecture's own: a sweep point's never are, and
    a run of an older spec (or simcore) is stale, with what changed."""
    if run.sweep_id is not None:
        return {"sweep": run.sweep, "reasons": ()}
    return {
        "sweep": None,
        "reasons": staleness(run.spec, run.simcore_version, run.architecture.to_spec()),
    }
