"""The architecture pages: the comparison, running its missing figures, the builder."""

from __future__ import annotations

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.db import transaction
from django.http import Http404
from django.shortcuts import redirect, render
from django.urls import reverse
from django.utils import timezone
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_edit
from simcore.errors import SpecError
from tradestudy.architectures.forms import (
    ArchitectureForm,
    CompareForm,
    FastsimImportForm,
    RunMissingForm,
)
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.comparison import (
    comparison,
    missing_combinations,
    runs_by_architecture,
)
from tradestudy.models import Architecture, Study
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
        return redirect(compare_url(architectures))
    missing = missing_combinations(runs_by_architecture(architectures))
    if not missing:
        messages.info(request, "every figure of the comparison is there already")
        return redirect(compare_url(architectures))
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


def compare_url(architectures) -> str:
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
@require_POST
@editor_somewhere
def architecture_import_fastsim(request):
    """Create an architecture, in the chosen project, from an uploaded FASTSim 3 vehicle
    file."""

    form = FastsimImportForm(request.POST, request.FILES, user=request.user)
    if form.is_valid():
        document = form.document
        if form.cleaned_data["name"]:
            document["name"] = form.cleaned_data["name"]
        project = form.cleaned_data["project"]
        if Architecture.objects.filter(project=project, name=document.get("name")).exists():
            form.add_error("name", "an architecture with this name already exists in the project")
        else:
            try:
                with transaction.atomic():
                    architecture = architecture_from_spec(
                        document, project=form.cleaned_data["project"]
                    )
            except SpecError as exc:
                form.add_error("file", f"{exc.field}: {exc.message}" if exc.field else exc.message)
            else:
                messages.success(request, f"architecture {architecture.name} imported from FASTSim")
                return redirect(
                    f"{reverse('tradestudy:study-new')}?architectures={architecture.pk}"
                )
    return render(
        request,
        "tradestudy/architecture_form.html",
        {"form": ArchitectureForm(user=request.user), "fastsim_form": form},
        status=400,
    )
