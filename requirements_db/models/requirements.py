"""Requirements and the test plan (test legs and test cases) that verifies them."""

from __future__ import annotations

from django.core.exceptions import ValidationError
from django.db import models

from evstudy.projects.models import project_field, unique_in_project
from requirements_db.choices import (
    METRICS,
    Category,
    Comparator,
    TestLegKind,
    VerificationMethod,
    VModelLevel,
)
from requirements_db.scenarios import ScenarioNotFoundError, scenario_path

METRIC_CHOICES = [(metric, metric) for metric in METRICS]


def validate_metric(value: str) -> None:
    """A simcore result key (the registry's figures, a validation's), or blank."""
    if value and value not in METRICS:
        raise ValidationError(f"unknown metric {value!r} (one of {', '.join(METRICS)})")


class MeasurableMixin(models.Model):
    """metric comparator threshold unit, e.g. ``ivm60_s <= 6.5 s``; all or nothing."""

    metric = models.CharField(
        max_length=50, validators=[validate_metric], blank=True, help_text="a simcore result key"
    )
    comparator = models.CharField(max_length=2, choices=Comparator, blank=True)
    threshold = models.FloatField(null=True, blank=True)
    unit = models.CharField(max_length=30, blank=True)

    class Meta:
        abstract = True

    @property
    def is_measurable(self) -> bool:
        return bool(self.metric)

    @property
    def criterion_text(self) -> str:
        if not self.is_measurable:
            return ""
        return f"{self.metric} {self.comparator} {self.threshold:g} {self.unit}".rstrip()

    def clean_measurable(self) -> None:
        given = {
            "metric": bool(self.metric),
            "comparator": bool(self.comparator),
            "threshold": self.threshold is not None,
        }
        if any(given.values()) and not all(given.values()):
            missing = [name for name, present in given.items() if not present]
            raise ValidationError(
                {
                    name: "is required when metric, comparator or threshold is given"
                    for name in missing
                }
            )


class Requirement(MeasurableMixin):
    """One requirement of the PSC, possibly refining a parent requirement."""

    identifier = models.CharField(
        max_length=50, help_text="e.g. PSC-PERF-001; unique within the project"
    )
    title = models.CharField(max_length=200)
    text = models.TextField()
    category = models.CharField(max_length=20, choices=Category)
    parent = models.ForeignKey(
        "self", on_delete=models.PROTECT, null=True, blank=True, related_name="children"
    )
    verification_method = models.CharField(
        max_length=20, choices=VerificationMethod, default=VerificationMethod.TEST
    )
    vmodel_level = models.CharField(
        "V-model level", max_length=3, choices=VModelLevel, default=VModelLevel.MIL
    )
    created_at = models.DateTimeField(auto_now_add=True)
    updated_at = models.DateTimeField(auto_now=True)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["identifier"]
        constraints = [
            models.UniqueConstraint(
                fields=["project", "identifier"], name="requirement_identifier_per_project"
            )
        ]

    def __str__(self) -> str:
        return f"{self.identifier} {self.title}"

    def clean(self) -> None:
        super().clean()
        unique_in_project(self, "identifier")
        self.clean_measurable()
        ancestor, seen = self.parent, set()
        while ancestor is not None:
            if self.pk is not None and ancestor.pk == self.pk:
                raise ValidationError({"parent": "a requirement cannot be its own ancestor"})
            if ancestor.pk in seen:
                break  # an existing loop above us; not this row's doing
            seen.add(ancestor.pk)
            ancestor = ancestor.parent


class TestLeg(models.Model):
    """A group of test cases with one purpose (safety, functionality, performance...)."""

    __test__ = False  # not a pytest test class despite the name

    identifier = models.CharField(
        max_length=50, help_text="e.g. TL-PERF; unique within the project"
    )
    name = models.CharField(max_length=200)
    kind = models.CharField(max_length=30, choices=TestLegKind)
    description = models.TextField(blank=True)
    order = models.PositiveIntegerField(default=0)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["order", "identifier"]
        constraints = [
            models.UniqueConstraint(
                fields=["project", "identifier"], name="test_leg_identifier_per_project"
            )
        ]

    def __str__(self) -> str:
        return f"{self.identifier} {self.name}"

    def clean(self) -> None:
        super().clean()
        unique_in_project(self, "identifier")


class TestCase(MeasurableMixin):
    """How one or more requirements are verified, and the criterion a verdict is computed from."""

    __test__ = False  # not a pytest test class despite the name

    identifier = models.CharField(
        max_length=50, help_text="e.g. TC-PERF-001; unique within the project of its leg"
    )
    title = models.CharField(max_length=200)
    leg = models.ForeignKey(TestLeg, on_delete=models.PROTECT, related_name="test_cases")
    description = models.TextField(blank=True)
    required_signals = models.JSONField(
        default=list, blank=True, help_text='signal names, e.g. ["vehicle_speed_mps"]'
    )
    procedure = models.TextField(blank=True)
    post_processing = models.TextField(blank=True)
    passing_criteria = models.TextField(
        blank=True, help_text="in words; metric below for a verdict"
    )
    test = models.CharField(
        max_length=20, blank=True, help_text="simcore test giving the metric, e.g. ivm60"
    )
    scenario = models.CharField(
        max_length=100,
        blank=True,
        help_text="PSC logic scenario verifying this case: a file name in fixtures/scenarios/ "
        "without .json, e.g. pm_power_up_nominal",
    )
    requirements = models.ManyToManyField(Requirement, related_name="test_cases", blank=True)
    created_at = models.DateTimeField(auto_now_add=True)
    updated_at = models.DateTimeField(auto_now=True)

    project_path = "leg__project"

    class Meta:
        ordering = ["identifier"]
        constraints = [
            # the project's uniqueness is clean()'s (the project is the leg's); within a leg,
            # the database holds it too
            models.UniqueConstraint(
                fields=["leg", "identifier"], name="test_case_identifier_per_leg"
            )
        ]

    def __str__(self) -> str:
        return f"{self.identifier} {self.title}"

    def clean(self) -> None:
        super().clean()
        self.clean_measurable()
        if self.leg_id is not None and self.identifier:
            clash = TestCase.objects.filter(
                identifier=self.identifier, leg__project_id=self.leg.project_id
            ).exclude(pk=self.pk)
            if clash.exists():
                raise ValidationError(
                    {"identifier": "a test case with this identifier exists in the project"}
                )
        signals = self.required_signals
        if not isinstance(signals, list) or not all(isinstance(s, str) for s in signals):
            raise ValidationError({"required_signals": "must be a list of signal names"})
        if self.scenario:
            try:
                scenario_path(self.scenario)
            except ScenarioNotFoundError as exc:
                raise ValidationError({"scenario": str(exc)}) from None
