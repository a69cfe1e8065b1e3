"""Forms of the requirements pages."""

from __future__ import annotations

from django import forms

from evstudy.projects import access
from evstudy.projects.forms import ProjectChoiceMixin
from evstudy.uploads import form_text
from requirements_db import interchange
from requirements_db.choices import (
    VALIDATION_METRICS,
    Category,
    VerificationMethod,
    VerificationStatus,
    VModelLevel,
)
from requirements_db.models import TestCase
from tradestudy.choices import RunStatus
from tradestudy.models import Run


def _blank(choices) -> list[tuple[str, str]]:
    return [("", "any"), *choices]


class RequirementFilterForm(forms.Form):
    project = forms.ModelChoiceField(queryset=None, required=False, empty_label="any")
    q = forms.CharField(required=False, label="Text", help_text="identifier, title or text")
    category = forms.ChoiceField(required=False, choices=_blank(Category.choices))
    status = forms.ChoiceField(required=False, choices=_blank(VerificationStatus.choices))
    vmodel_level = forms.ChoiceField(
        required=False, choices=_blank(VModelLevel.choices), label="V-model level"
    )
    verification_method = forms.ChoiceField(
        required=False, choices=_blank(VerificationMethod.choices), label="Verification method"
    )

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.fields["project"].queryset = access.projects_for(user).order_by("name")


def runs_for(test_case, limit: int = 50):
    """Succeeded runs that can verify ``test_case``: of its project, of its test or an
    all/range run holding it."""
    runs = Run.objects.filter(
        status=RunStatus.SUCCEEDED, architecture__project_id=access.project_id_of(test_case)
    ).select_related("architecture")
    if test_case.test:
        tests = {test_case.test, "all"}
        if test_case.test in ("udds", "hwfet"):
            tests.add("range")
        runs = runs.filter(test__in=tests)
    return runs.defer("spec", "results").order_by("-finished_at")[:limit]


class AttachRunForm(forms.Form):
    run = forms.ModelChoiceField(queryset=Run.objects.none(), label="Run")
    note = forms.CharField(required=False, max_length=500)

    def __init__(self, test_case, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.test_case = test_case
        self.fields["run"].queryset = Run.objects.filter(
            pk__in=[r.pk for r in runs_for(test_case)]
        ).select_related("architecture")
        self.fields["run"].label_from_instance = lambda run: (
            f"{run.architecture.name} / {run.test} / {run.strategy or 'spec strategy'} / "
            f"{run.finished_at:%Y-%m-%d %H:%M}"
        )
        self.prefix = f"case-{test_case.pk}"


class RequirementImportForm(ProjectChoiceMixin, forms.Form):
    """A requirement set (CSV or ReqIF) imported into one of the user's projects."""

    project_help = "the project the requirements go to"

    file = forms.FileField(
        label="Requirement set (CSV or ReqIF)", help_text="as the export writes it"
    )
    file_format = forms.ChoiceField(
        choices=[("", "from the file"), ("csv", "CSV"), ("reqif", "ReqIF")],
        required=False,
        label="Format",
    )

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.setup_project(user)

    def clean(self):
        cleaned = super().clean()
        self.clean_project_choice()
        return cleaned

    def clean_file(self):
        upload = self.cleaned_data["file"]
        self.text = form_text(upload)
        self.guessed = interchange.guess_format(upload.name or "", self.text)
        return upload


class AttachValidationForm(forms.Form):
    """A test case of the validation's project (evidence stays within its project)."""

    test_case = forms.ModelChoiceField(queryset=None, label="Test case")
    note = forms.CharField(required=False, max_length=500)

    def __init__(self, *args, project_id, **kwargs):
        super().__init__(*args, **kwargs)
        self.fields["test_case"].queryset = TestCase.objects.filter(
            metric__in=VALIDATION_METRICS, leg__project_id=project_id
        ).order_by("identifier")
        self.fields["test_case"].label_from_instance = lambda case: (
            f"{case.identifier}: {case.criterion_text}"
        )
        self.fields["test_case"].help_text = "test cases judging a validation figure"
