"""Forms of the validation, sweep, calibration and FASTSim import pages; every error is reported
on the field at fault (a logged drive's bad line on the file field, a parameter the vehicle
lacks on that parameter's field)."""

from __future__ import annotations

from django import forms
from django.core.exceptions import ValidationError

from evstudy.projects import access
from evstudy.projects.forms import scope, with_project
from evstudy.uploads import form_text
from simcore.logdata import LogDataError, parse_log_csv
from tradestudy.choices import STRATEGY_FORM_CHOICES
from tradestudy.models import Architecture

STRATEGY_OR_SPEC = [("", "the spec's own"), *STRATEGY_FORM_CHOICES]
REGEN_OR_SPEC = [("", "the spec's own"), ("on", "on"), ("off", "off")]


def parameter_choices(whitelist: tuple[str, ...]) -> list[tuple[str, str]]:
    """The whitelist with each drive-unit parameter spelled out per axle."""
    out = []
    for path in whitelist:
        if path.startswith("drive_units[*]."):
            rest = path.removeprefix("drive_units[*].")
            out += [(f"drive_units[{axle}].{rest}", f"{axle} unit: {rest}") for axle in AXLES]
        else:
            out.append((path, path))
    return out


AXLES = ("front", "rear")


def regen_value(raw: str) -> bool | None:
    return {"on": True, "off": False}.get(raw or "")


def parse_log_upload(upload, name: str = ""):
    """The uploaded CSV as a LoggedDrive; ValidationError saying the line at fault."""
    text = form_text(upload)
    try:
        return parse_log_csv(text, name=name or upload.name or "log")
    except LogDataError as exc:
        raise ValidationError(str(exc)) from None


def architecture_queryset():
    return Architecture.objects.order_by("name").select_related("project")


class ArchitectureJobForm(forms.Form):
    """A form that submits a job on an architecture: it offers the architectures of the
    projects where the user is an editor; one of a project where the user is a viewer is
    refused with a 403 (PermissionDenied out of is_valid())."""

    action = "submitting it"

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.user = user
        scope(self.fields["architecture"], user, label=with_project(str, user))

    def clean_architecture(self):
        architecture = self.cleaned_data["architecture"]
        access.require_object(self.user, architecture, access.WRITE, self.action)
        return architecture
