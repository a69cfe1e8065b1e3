"""Forms of the requirements pages."""

from __future__ import annotations

from django import forms
from django.core.exceptions import ValidationError
from django.utils import timezone

from evstudy.projects import access
from evstudy.projects.forms import ProjectChoiceMixin
from evstudy.uploads import form_text
from requirements_db import display, interchange
from requirements_db.choices import (
    VALIDATION_METRICS,
    Category,
    VerificationMethod,
    VerificationStatus,
    VModelLevel,
)
from requirements_db.models import TestCase
from requirements_db.verification import measured_value
from tradestudy.choices import RunStatus
from tradestudy.models import Architecture, Run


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


def runs_for(test_case, limit: int = 50, *, include_sweep_points: bool = False):
    """Succeeded runs that can verify ``test_case``: of its project, of its test or an
    all/range run holding it, newest first; a sweep's points only with
    ``include_sweep_points``."""
    runs = Run.objects.filter(
        status=RunStatus.SUCCEEDED, architecture__project_id=access.project_id_of(test_case)
    ).select_related("architecture")
    if not include_sweep_points:
        runs = runs.filter(sweep__isnull=True)
    if test_case.test:
        tests = {test_case.test, "all"}
        if test_case.test in ("udds", "hwfet"):
            tests.add("range")
        runs = runs.filter(test__in=tests)
    return runs.defer("spec").order_by("-finished_at")[:limit]


REGEN_LABELS = {True: "regen on", False: "regen off", None: "spec regen"}


def run_label(run: Run, test_case: TestCase) -> str:
    """A run as the attach form lists it: architecture, test, strategy, regen, the figure the
    test case judges with its unit, the date, and for a sweep point its index."""
    value = measured_value(test_case, run.results or {})
    figure = (
        display.value_text(test_case.test, test_case.metric, value, test_case.unit)
        if value is not None
        else f"no {display.figure(test_case.test, test_case.metric).label}"
    )
    finished = f"{timezone.localtime(run.finished_at):%Y-%m-%d %H:%M}" if run.finished_at else "-"
    parts = [
        run.architecture.name,
        display.run_test_label(run),
        run.strategy or "spec strategy",
        REGEN_LABELS[run.regen],
        figure,
        finished,
    ]
    if run.sweep_id:
        parts.append(f"sweep point {run.point_index}")
    return " / ".join(parts)


class AttachRunForm(forms.Form):
    """A run of the test case's project judged on its criterion. ``include_sweep_points``
    (from the bound data when bound) lists a sweep's points too; the page asks for it with
    ``?sweep_points=1``."""

    run = forms.ModelChoiceField(queryset=Run.objects.none(), label="Run")
    include_sweep_points = forms.BooleanField(required=False, widget=forms.HiddenInput)
    note = forms.CharField(required=False, max_length=500)

    def __init__(self, test_case, *args, include_sweep_points: bool = False, **kwargs):
        kwargs.setdefault("prefix", f"case-{test_case.pk}")
        super().__init__(*args, **kwargs)
        self.test_case = test_case
        if self.is_bound:
            raw = self.data.get(self.add_prefix("include_sweep_points"), "")
            include_sweep_points = raw.lower() in ("true", "on", "1")
        self.include_sweep_points = include_sweep_points
        self.fields["include_sweep_points"].initial = include_sweep_points
        shown = runs_for(test_case, include_sweep_points=include_sweep_points)
        self.fields["run"].queryset = (
            Run.objects.filter(pk__in=[r.pk for r in shown])
            .select_related("architecture")
            .defer("spec")
            .order_by("-finished_at")
        )
        self.fields["run"].label_from_instance = lambda run: run_label(run, test_case)
        judged = (
            display.figure(test_case.test, test_case.metric).label if test_case.metric else "figure"
        )
        self.fields["run"].help_text = f"architecture / test / strategy / regen / {judged} / date"

    def clean_run(self):
        """A run that reports the figure the test case judges (what verify_with_run needs)."""
        run = self.cleaned_data["run"]
        case = self.test_case
        if case.is_measurable and measured_value(case, run.results or {}) is None:
            figure = display.figure(case.test, case.metric).label
            raise ValidationError(
                f"this {display.run_test_label(run)} run has no {figure}: choose a run of "
                f"{display.test_label(case.test) or 'a test'} that reports it"
            )
        return run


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
            f"{case.identifier}: {display.criterion_of(case)}"
        )
        self.fields["test_case"].help_text = "test cases judging a validation figure"


class DesignOfRecordForm(forms.Form):
    """An owner's choice of the project's design of record, among its architectures."""

    design_of_record = forms.ModelChoiceField(
        queryset=None,
        required=False,
        empty_label="none (the newest evidence of any architecture)",
        label="Design of record",
    )

    def __init__(self, project, *args, **kwargs):
        kwargs.setdefault("prefix", f"project-{project.pk}")
        kwargs.setdefault("initial", {"design_of_record": project.design_of_record_id})
        super().__init__(*args, **kwargs)
        self.project = project
        self.fields["design_of_record"].queryset = Architecture.objects.filter(
            project=project
        ).order_by("name")
