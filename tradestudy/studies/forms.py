"""The form of a new study."""

from __future__ import annotations

from django import forms

from evstudy.projects.forms import ProjectChoiceMixin, scope, with_project
from tradestudy.architectures.forms import REGEN_CHOICES
from tradestudy.choices import STRATEGY_FORM_CHOICES, TEST_CHOICES
from tradestudy.forms import StrategyCheckboxes
from tradestudy.models import Architecture, Study
from tradestudy.studies.services import study_problems


class StudyForm(ProjectChoiceMixin, forms.ModelForm):
    """A new study of architectures of one project; left blank, the project is theirs."""

    project_help = "blank: the project of the architectures"

    architectures = forms.ModelMultipleChoiceField(
        queryset=Architecture.objects.order_by("name").select_related("project"),
        widget=forms.CheckboxSelectMultiple,
    )
    tests = forms.MultipleChoiceField(choices=TEST_CHOICES, widget=forms.CheckboxSelectMultiple)
    strategies = forms.MultipleChoiceField(
        choices=STRATEGY_FORM_CHOICES,
        required=False,
        widget=StrategyCheckboxes,
        help_text="none: each spec's own strategy",
    )
    regen = forms.MultipleChoiceField(
        choices=REGEN_CHOICES,
        required=False,
        widget=forms.CheckboxSelectMultiple,
        help_text="none: each spec's own setting",
    )

    class Meta:
        model = Study
        fields = ["name", "description", "architectures"]
        widgets = {"description": forms.Textarea(attrs={"rows": 2})}

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        scope(self.fields["architectures"], user, label=with_project(str, user))
        self.setup_project(user)

    def clean(self):
        cleaned = super().clean()
        architectures = list(cleaned.get("architectures") or [])
        project = self.clean_project_choice(related=architectures)
        if project is not None:
            self.instance.project = project
            self.same_project_errors(project, {"architectures": architectures})
        self.instance.tests = list(cleaned.get("tests") or [])
        self.instance.strategies = list(cleaned.get("strategies") or [])
        order = [value for value, _ in REGEN_CHOICES]
        self.instance.regen_options = [
            value == "on" for value in order if value in (cleaned.get("regen") or [])
        ]
        # the API's check: the runs one request may create, GO only on energy cycles
        problems = study_problems(
            architectures,
            self.instance.tests,
            self.instance.strategies,
            self.instance.regen_options,
        )
        for field, messages in problems.items():
            for message in messages:
                self.add_error(field, message)
        return cleaned
