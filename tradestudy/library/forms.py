"""Forms of the drive-cycle pages: a CSV upload (a bad file's line named on the file field) and
a run of an architecture on a cycle."""

from __future__ import annotations

from django import forms
from django.core.exceptions import ValidationError

from evstudy.projects import access
from evstudy.projects.forms import ProjectChoiceMixin
from evstudy.uploads import form_text
from simcore.cycles import parse_cycle_csv
from simcore.errors import CycleError
from tradestudy.forms import (
    REGEN_OR_SPEC,
    STRATEGY_OR_SPEC,
    ArchitectureJobForm,
    regen_value,
)
from tradestudy.library.cycles import cycle_values
from tradestudy.models import Architecture, DriveCycle


class CycleUploadForm(ProjectChoiceMixin, forms.Form):
    project_help = "the project the cycle belongs to"

    name = forms.CharField(max_length=100)
    description = forms.CharField(required=False, widget=forms.Textarea(attrs={"rows": 2}))
    file = forms.FileField(
        label="Speed trace (CSV)",
        help_text="time_s and one of speed_mps, speed_kph, speed_mph; optional grade",
    )

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.setup_project(user)

    def clean_name(self):
        name = self.cleaned_data["name"]
        if DriveCycle.objects.filter(name=name).exists():
            raise ValidationError("a cycle with this name already exists")
        return name

    def clean_file(self):
        upload = self.cleaned_data["file"]
        try:
            self.cycle = parse_cycle_csv(form_text(upload), name=self.data.get("name") or "cycle")
        except CycleError as exc:
            raise ValidationError(str(exc)) from None
        return upload

    def clean(self):
        cleaned = super().clean()
        self.clean_project_choice()
        return cleaned

    def save(self) -> DriveCycle:
        row = DriveCycle(
            name=self.cleaned_data["name"],
            description=self.cleaned_data["description"],
            project=self.cleaned_data["project"],
            **cycle_values(self.cycle),
        )
        row.full_clean()
        row.save()
        return row


class CycleRunForm(ArchitectureJobForm):
    """Run an architecture of the cycle's project on the cycle (a shared cycle: any project)."""

    action = "running it"

    architecture = forms.ModelChoiceField(
        queryset=Architecture.objects.order_by("name").select_related("project")
    )
    strategy = forms.ChoiceField(choices=STRATEGY_OR_SPEC, required=False)
    regen = forms.ChoiceField(choices=REGEN_OR_SPEC, required=False, label="Regen")

    def __init__(self, *args, user, cycle: DriveCycle, **kwargs):
        super().__init__(*args, user=user, **kwargs)
        self.cycle = cycle

    def clean_architecture(self):
        architecture = super().clean_architecture()
        project = self.cycle.project_id
        if project is not None and access.project_id_of(architecture) != project:
            raise ValidationError(
                f"the cycle belongs to project {self.cycle.project}: choose one of its "
                "architectures"
            )
        return architecture

    def clean_regen(self):
        return regen_value(self.cleaned_data["regen"])
