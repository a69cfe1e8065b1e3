"""The architecture forms: the comparison's choices, the builder, running the missing figures."""

from __future__ import annotations

from django import forms
from django.core.exceptions import ValidationError
from django.forms.models import construct_instance

import simcore
from evstudy.projects.forms import ProjectChoiceMixin, scope, with_project
from evstudy.projects.models import unique_in_project
from evstudy.uploads import form_text
from simcore.fastsim_import import parse_fastsim_yaml
from simcore.spec import SCHEMA
from tradestudy.choices import STRATEGY_FORM_CHOICES, TEST_CHOICES
from tradestudy.comparison import TRACE_CYCLES
from tradestudy.models import Architecture

REGEN_CHOICES = [("on", "regen on"), ("off", "regen off")]


class CompareForm(forms.Form):
    architectures = forms.ModelMultipleChoiceField(
        queryset=Architecture.objects.order_by("name"),
        widget=forms.CheckboxSelectMultiple,
        help_text="choose 2 to 5",
    )
    cycle = forms.ChoiceField(
        choices=[(c, c.upper()) for c in TRACE_CYCLES],
        initial="udds",
        required=False,
        help_text="drive cycle of the speed, torque and SoC traces",
    )

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        field = self.fields["architectures"]
        field.queryset = field.queryset.select_related("project")
        scope(field, user, act=False, label=with_project(str, user))

    def clean_architectures(self):
        chosen = self.cleaned_data["architectures"]
        if not 2 <= len(chosen) <= 5:
            raise ValidationError(f"choose 2 to 5 architectures (got {len(chosen)})")
        return chosen

    def clean_cycle(self):
        return self.cleaned_data.get("cycle") or "udds"


LIBRARY_FIELDS = ("body", "battery", "front_drive_unit", "rear_drive_unit")


class ArchitectureForm(ProjectChoiceMixin, forms.ModelForm):
    """A new architecture from library rows (the shared library's and its project's); the
    model's validation (simcore's parse_spec included) reports on the field at fault."""

    strategy = forms.ChoiceField(
        choices=STRATEGY_FORM_CHOICES,
        initial=SCHEMA["controller"].children["strategy"].default,
        help_text="torque-distribution strategy",
    )
    regen = forms.BooleanField(required=False, initial=True, label="Regenerative braking")
    tests = forms.MultipleChoiceField(
        choices=TEST_CHOICES,
        required=False,
        widget=forms.CheckboxSelectMultiple,
        label="Run these tests now",
        help_text="submits a study for the new architecture",
    )

    class Meta:
        model = Architecture
        fields = ["name", "body", "battery", "front_drive_unit", "rear_drive_unit"]

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.fields["battery"].required = True
        self.fields["front_drive_unit"].help_text = "optional; at least one drive unit"
        self.fields["rear_drive_unit"].help_text = "optional; at least one drive unit"
        for name in LIBRARY_FIELDS:
            field = self.fields[name]
            field.queryset = field.queryset.select_related("project")
            scope(field, user, act=False, label=with_project(str, user))
        self.setup_project(user)

    def clean(self):
        cleaned = super().clean()
        project = self.clean_project_choice()
        if project is not None:
            self.instance.project = project
            self.same_project_errors(project, {f: cleaned.get(f) for f in LIBRARY_FIELDS})
        if not cleaned.get("front_drive_unit") and not cleaned.get("rear_drive_unit"):
            message = "choose a front or a rear drive unit (or both)"
            self.add_error("front_drive_unit", message)
            self.add_error("rear_drive_unit", message)
        # The controller is not a form field; the model's clean validates the whole document.
        self.instance.controller = {
            "strategy": cleaned.get("strategy") or "FR",
            "regen": bool(cleaned.get("regen")),
        }
        return cleaned

    def _post_clean(self):
        if not self.has_error("front_drive_unit"):
            super()._post_clean()
            return
        # clean() has reported the missing drive unit; the model's clean would say it again,
        # so check only what else the row must satisfy (a name unique in its project).
        construct_instance(self, self.instance, self._meta.fields, self._meta.exclude)
        try:
            unique_in_project(self.instance, "name")
        except ValidationError as exc:
            self._update_errors(exc)


class RunMissingForm(forms.Form):
    """The architectures of a comparison (the view answers 404 for one the user cannot see)."""

    architectures = forms.ModelMultipleChoiceField(queryset=Architecture.objects.all())


class FastsimImportForm(ProjectChoiceMixin, forms.Form):
    file = forms.FileField(label="FASTSim 3 vehicle (YAML)")
    name = forms.CharField(required=False, max_length=200, help_text="blank: the file's name")

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.setup_project(user)
        # the new-architecture page holds this form and ArchitectureForm: ids of their own
        self.auto_id = "id_fastsim_%s"

    def clean(self):
        cleaned = super().clean()
        self.clean_project_choice()
        return cleaned

    def clean_file(self):
        upload = self.cleaned_data["file"]
        text = form_text(upload)
        try:
            self.document = parse_fastsim_yaml(text, source=upload.name or "")
        except simcore.SimcoreInputError as exc:
            raise ValidationError(str(exc)) from None
        return upload
