"""The study pages: the list, a new study, a study with its runs' live progress."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import reverse

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere
from tradestudy.architectures.views import compare_url
from tradestudy.choices import RunStatus
from tradestudy.models import Study
from tradestudy.studies import services as study_services
from tradestudy.studies.forms import StudyForm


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
            "compare_url": compare_url(architectures) if 2 <= len(architectures) <= 5 else "",
        },
    )
