"""The architecture's edit page: its spec in a form, and its vehicle-spec/1 document downloaded
and uploaded whole."""

from __future__ import annotations

import copy
import json

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db import transaction
from django.http import HttpRequest, HttpResponse
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import NoReverseMatch, reverse
from django.utils.text import slugify
from django.views.decorators.http import require_GET, require_http_methods, require_POST

from evstudy.projects import access
from evstudy.web.roles import may_edit
from simcore.errors import SpecError
from tradestudy.architectures.forms import ArchitectureEditForm, SpecUploadForm
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.figures import CHANGES_SHOWN, physics_of, spec_changes
from tradestudy.models import Architecture


def visible_architecture(request: HttpRequest, pk: int) -> Architecture:
    """The architecture if the user may see it (404 otherwise, as if it did not exist)."""
    architectures = Architecture.objects.select_related(
        "project", "body", "battery", "front_drive_unit", "rear_drive_unit"
    )
    return get_object_or_404(access.visible(architectures, request.user), pk=pk)


def detail_url(pk: int) -> str:
    """The architecture's detail page, where its figures are re-run."""
    try:
        return reverse("tradestudy:architecture-detail", args=[pk])
    except NoReverseMatch:
        return f"/architectures/{pk}/"  # the detail page's path


def changed_message(before: dict, after: dict) -> str:
    """What a saved change did to the spec, and what it means for the figures of its runs."""
    name = after["name"]
    if physics_of(before) == physics_of(after):
        return (
            f"{name} saved: only its name or notes changed, so the figures of earlier runs "
            "still stand"
        )
    changes = spec_changes(before, after)
    shown = "; ".join(changes[:CHANGES_SHOWN])
    if len(changes) > CHANGES_SHOWN:
        shown += f"; and {len(changes) - CHANGES_SHOWN} more"
    return (
        f"{name} saved; the spec changed ({shown}), so the figures of earlier runs are now "
        "stale: re-run them from this page"
    )


def _edit_page(
    request: HttpRequest,
    architecture: Architecture,
    form: ArchitectureEditForm | None = None,
    upload_form: SpecUploadForm | None = None,
    status: int = 200,
) -> HttpResponse:
    editable = may_edit(request.user, architecture)
    context = {
        "architecture": architecture,
        "may_edit": editable,
        "detail_url": detail_url(architecture.pk),
        "spec_text": json.dumps(architecture.to_spec(), indent=2, ensure_ascii=False),
    }
    if editable:
        context["form"] = form or ArchitectureEditForm(instance=architecture, user=request.user)
        context["upload_form"] = upload_form or SpecUploadForm()
    return render(request, "tradestudy/architecture_edit.html", context, status=status)


@login_required
@require_http_methods(["GET", "POST"])
def architecture_edit(request: HttpRequest, pk: int) -> HttpResponse:
    """Edit an architecture's spec in a form (editors of its project; viewers see the spec)."""
    architecture = visible_architecture(request, pk)
    if request.method != "POST":
        return _edit_page(request, architecture)
    access.require_object(request.user, architecture, access.WRITE, "editing the architecture")
    before = architecture.to_spec()
    form = ArchitectureEditForm(request.POST, instance=architecture, user=request.user)
    if not form.is_valid():
        # the form has put what it was given on its instance: show the stored one
        return _edit_page(request, visible_architecture(request, pk), form=form, status=400)
    after = form.instance.to_spec()
    if after == before:
        messages.info(request, "nothing changed: the spec is as it was, and so are its figures")
        return redirect(detail_url(pk))
    with transaction.atomic():
        form.save()
    messages.success(request, changed_message(before, after))
    return redirect(detail_url(pk))


@login_required
@require_GET
def architecture_spec_download(request: HttpRequest, pk: int) -> HttpResponse:
    """The architecture's vehicle-spec/1 document as a JSON file."""
    architecture = visible_architecture(request, pk)
    text = json.dumps(architecture.to_spec(), indent=2, ensure_ascii=False) + "\n"
    response = HttpResponse(text, content_type="application/json; charset=utf-8")
    filename = slugify(architecture.name) or f"architecture-{architecture.pk}"
    response["Content-Disposition"] = f'attachment; filename="{filename}.json"'
    return response


@login_required
@require_POST
def architecture_spec_upload(request: HttpRequest, pk: int) -> HttpResponse:
    """Replace an architecture's spec with an uploaded vehicle-spec/1 document (editors)."""
    architecture = visible_architecture(request, pk)
    access.require_object(request.user, architecture, access.WRITE, "replacing its spec")
    form = SpecUploadForm(request.POST, request.FILES)
    if form.is_valid():
        document = form.document
        before = architecture.to_spec()
        if document == before:
            messages.info(request, "the uploaded document is the spec as it is: nothing changed")
            return redirect(detail_url(pk))
        name = document.get("name")
        clash = Architecture.objects.filter(project_id=architecture.project_id, name=name)
        if isinstance(name, str) and clash.exclude(pk=pk).exists():
            form.add_error("file", f"name: an architecture named {name!r} exists in the project")
        else:
            try:
                with transaction.atomic():
                    replaced = architecture_from_spec(
                        copy.deepcopy(document), architecture=architecture
                    )
            except SpecError as exc:
                form.add_error("file", str(exc))
            except ValidationError as exc:
                form.add_error("file", exc.messages)
            else:
                messages.success(request, changed_message(before, replaced.to_spec()))
                return redirect(detail_url(pk))
    # architecture_from_spec sets the document's values on the instance before it refuses one
    return _edit_page(request, visible_architecture(request, pk), upload_form=form, status=400)
