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
from tradestudy.choices import STRATEGY_FORM_CHOICES, strategy_description
from tradestudy.formatting import spec_path_label
from tradestudy.models import Architecture

STRATEGY_OR_SPEC = [("", "the spec's own"), *STRATEGY_FORM_CHOICES]
REGEN_OR_SPEC = [("", "the spec's own"), ("on", "on"), ("off", "off")]
STRATEGY_HELP = "torque-distribution strategy; hover one for how it splits the torque"


class StrategyOptions:
    """A choice widget of strategies ("PO: Penalised optimal"): each option carries what the
    strategy does (its registry description) as its tooltip."""

    def create_option(self, name, value, label, selected, index, subindex=None, attrs=None):
        option = super().create_option(name, value, label, selected, index, subindex, attrs)
        description = strategy_description(str(value or ""))
        if description:
            option["attrs"]["title"] = description
            option["description"] = description
        return option


class StrategySelect(StrategyOptions, forms.Select):
    pass


class StrategyCheckboxes(StrategyOptions, forms.CheckboxSelectMultiple):
    """Strategies to tick, each with its description beside it (a phone shows no tooltip)."""

    option_template_name = "tradestudy/widgets/strategy_option.html"


def strategy_field(*, own: bool = True, **kwargs) -> forms.ChoiceField:
    """A strategy choice ("code: label", the description as each option's tooltip); ``own``
    offers "the spec's own" first, as blank."""
    kwargs.setdefault("required", not own)
    kwargs.setdefault("help_text", STRATEGY_HELP)
    choices = STRATEGY_OR_SPEC if own else STRATEGY_FORM_CHOICES
    return forms.ChoiceField(choices=choices, widget=StrategySelect, **kwargs)


def parameter_choices(whitelist: tuple[str, ...]) -> list[tuple[str, str]]:
    """The whitelist with each drive-unit parameter spelled out per axle, each in words
    ("Rear unit gear ratio")."""
    paths = []
    for path in whitelist:
        if path.startswith("drive_units[*]."):
            rest = path.removeprefix("drive_units[*].")
            paths += [f"drive_units[{axle}].{rest}" for axle in AXLES]
        else:
            paths.append(path)
    return [(path, spec_path_label(path)) for path in paths]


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
