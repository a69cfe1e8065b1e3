"""The architecture pages: the comparison, running its missing figures, the builder."""

from __future__ import annotations

from collections.abc import Callable

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.db import transaction
from django.http import Http404
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import NoReverseMatch, reverse
from django.utils import timezone
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_create, may_edit
from simcore.errors import SpecError
from tradestudy import summary
from tradestudy.architectures.forms import (
    ArchitectureForm,
    CompareForm,
    FastsimImportForm,
    RunMissingForm,
    with_chosen_ids,
)
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.choices import strategy_label
from tradestudy.comparison import HEADLINE, comparison, missing_combinations
from tradestudy.figures import figures_for, figures_of, leaves
from tradestudy.formatting import capitalised, spec_label, spec_value
from tradestudy.models import Architecture, Study
from tradestudy.studies import services as study_services

# Sections other apps add to the comparison and to an architecture's page: each is called as
# ``section(request, architectures)`` and returns HTML ("" for nothing). The requirements app
# adds which candidates meet which requirement (requirements_db.compliance).
COMPARE_SECTIONS: list[Callable[..., str]] = []
ARCHITECTURE_SECTIONS: list[Callable[..., str]] = []


@login_required
def compare(request):
    if "with" in request.GET and "architectures" not in request.GET:
        # "compare with others" from an architecture's page: it ticked, the user adds more
        form = CompareForm(
            initial={"architectures": request.GET.getlist("with")}, user=request.user
        )
    else:
        form = CompareForm(with_chosen_ids(request.GET) if request.GET else None, user=request.user)
    context = {"form": form}
    if form.is_valid():
        architectures = list(
            form.cleaned_data["architectures"].select_related(
                "body", "battery", "front_drive_unit", "rear_drive_unit", "project"
            )
        )
        baseline = form.cleaned_data["baseline"]
        index = next((i for i, a in enumerate(architectures) if a.pk == baseline), 0)
        context.update(comparison(architectures, form.cleaned_data["cycle"], index))
        context["cycle"] = form.cleaned_data["cycle"]
        projects = {a.project_id for a in architectures}
        context["may_run_missing"] = len(projects) == 1 and may_edit(request.user, architectures[0])
        context["several_projects"] = len(projects) > 1
        context["compliance_url"] = _compliance_url(architectures)
        context["winners"] = summary.figure_winners(architectures, context["figure_rows"])
        context["risk_verdicts"] = summary.risk_verdicts(architectures, request.user)
        context["trade_off_verdicts"] = summary.trade_off_verdicts(architectures, request.user)
        context["sections"] = [section(request, architectures) for section in COMPARE_SECTIONS]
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
    missing = missing_combinations(figures_of(architectures))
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
        status=400 if request.method == "POST" else 200,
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


# ---------------------------------------------------------------------------------------------
# The architecture pages: the list with headline figures, and one architecture


def _architectures(request):
    rows = Architecture.objects.select_related(
        "project", "body", "battery", "front_drive_unit", "rear_drive_unit", "derived_from"
    )
    return access.visible(rows, request.user)


@login_required
def architecture_list(request):
    """Every architecture of the user's projects: layout, mass, units, battery and its own
    headline figures (stale ones marked)."""
    architectures = list(_architectures(request).order_by("project__name", "name"))
    table = figures_of(architectures)
    headline = [(proc, fig) for proc, fig in HEADLINE]
    rows = [
        {
            "architecture": entry.architecture,
            "units": [(axle, unit) for axle, unit in entry.architecture.drive_units_by_axle()],
            "cells": [entry.figure(proc.name, fig.key).cell() for proc, fig in headline],
        }
        for entry in table
    ]
    columns = [{"label": capitalised(fig.label), "unit": fig.unit} for _, fig in headline]
    return render(
        request,
        "tradestudy/architecture_list.html",
        {"rows": rows, "columns": columns, "may_create": may_create(request.user)},
    )


def spec_sections(document: dict) -> list[dict]:
    """The spec document as readable sections of (label, value) rows."""

    def rows(values: dict) -> list[tuple[str, str]]:
        out = []
        for key, value in values.items():
            if key in ("axle", "name", "notes"):
                continue
            for path, leaf in leaves(value, key):
                label = " / ".join(spec_label(part) for part in path.split("."))
                shown = strategy_label(leaf) if path == "strategy" else spec_value(leaf)
                out.append((label, shown))
        return out

    sections = [{"title": "Body", "rows": rows(document.get("body") or {})}]
    battery = document.get("battery")
    sections.append(
        {
            "title": "Battery",
            "rows": rows(battery) if battery else [("", "simcore's default battery")],
        }
    )
    for unit in document.get("drive_units") or []:
        title = f"{unit.get('axle', '').capitalize()} drive unit: {unit.get('name') or 'generic'}"
        sections.append({"title": title, "rows": rows(unit)})
    for key, title in (("controller", "Controller"), ("environment", "Environment")):
        values = document.get(key)
        sections.append(
            {"title": title, "rows": rows(values) if values else [("", "simcore's defaults")]}
        )
    return sections


@login_required
def architecture_detail(request, pk: int):
    architecture = get_object_or_404(_architectures(request), pk=pk)
    entry = figures_for(architecture)
    figures = [item for item in entry.figures() if item.value is not None or item.figure.headline]
    cells = [(item, item.cell()) for item in figures]
    missing = missing_combinations([entry])
    stale = sum(1 for item in figures if item.value is not None and not item.current)
    context = {
        "architecture": architecture,
        "figures": cells,
        "stale_count": stale,
        "missing_count": len(missing),
        "sections": spec_sections(entry.spec),
        "studies": architecture.studies.order_by("-created_at")[:20],
        "sweeps": architecture.sweeps.order_by("-created_at")[:20],
        "calibrations": architecture.calibrations.order_by("-created_at")[:20],
        "derived": architecture.derived_versions.order_by("name"),
        "may_edit": may_edit(request.user, architecture),
        "unit_links": _unit_links(architecture),
        "compliance_url": _compliance_url([architecture]),
        "extra_sections": [section(request, [architecture]) for section in ARCHITECTURE_SECTIONS],
    }
    return render(request, "tradestudy/architecture_detail.html", context)


def _unit_links(architecture: Architecture) -> list[tuple[str, str, str]]:
    """(what, name, library page URL) of the architecture's library parts."""
    parts = [("body", architecture.body, "body-detail")]
    if architecture.battery is not None:
        parts.append(("battery", architecture.battery, "battery-detail"))
    for axle, unit in architecture.drive_units_by_axle():
        parts.append((f"{axle} drive unit", unit, "drive-unit-detail"))
    links = []
    for what, part, name in parts:
        try:
            url = reverse(f"tradestudy:{name}", args=[part.pk])
        except NoReverseMatch:
            url = ""
        links.append((what, str(part.name or "generic"), url))
    return links


def _compliance_url(architectures) -> str:
    """The compliance matrix of these architectures ("" while there is no such page)."""
    try:
        base = reverse("requirements_db:compliance")
    except NoReverseMatch:
        return ""
    return f"{base}?architectures={','.join(str(a.pk) for a in architectures)}"
