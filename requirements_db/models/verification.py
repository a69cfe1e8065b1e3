"""Evidence: a simulation run, an uploaded test log, a PSC logic scenario run or a model
validation on a logged drive attached to a test case, with its verdict.

The criterion (metric, comparator, threshold) is copied at the time of judging, so a verdict
shows what it was judged against even after the test case changes; the change makes the
evidence stale (requirements_db.status.staleness). A scenario verdict has no metric: it is
the scenario's own pass/fail, and the evidence keeps the scenario file's SHA-256 and the simcore
version that ran it, so editing either makes it stale.

Evidence names the architecture it was judged on (the run's, the test log's or the validation's),
and a status is computed for one architecture at a time (requirements_db.status). Evidence that
names none - a scenario verdict, a test log of no architecture - counts for every architecture.
"""

from __future__ import annotations

from django.conf import settings
from django.db import models

from evstudy.projects.models import project_field
from requirements_db.choices import Comparator, Verdict

from .requirements import TestCase, validate_metric


class TestLog(models.Model):
    """Figures measured on a vehicle or a rig, uploaded as CSV (metric,value) or JSON."""

    __test__ = False  # not a pytest test class despite the name

    name = models.CharField(max_length=200)
    description = models.TextField(blank=True)
    values = models.JSONField(help_text='metric -> measured value, e.g. {"ivm60_s": 6.2}')
    file_name = models.CharField(max_length=255, blank=True)
    architecture = models.ForeignKey(
        "tradestudy.Architecture",
        on_delete=models.SET_NULL,
        null=True,
        blank=True,
        related_name="test_logs",
        help_text="the vehicle the log was recorded on, if it is one of the architectures",
    )
    uploaded_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True, related_name="+"
    )
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["-created_at", "name"]

    def __str__(self) -> str:
        return self.name


class Verification(models.Model):
    """One piece of evidence for a test case: the value measured and the verdict on it."""

    test_case = models.ForeignKey(TestCase, on_delete=models.CASCADE, related_name="verifications")
    run = models.ForeignKey(
        "tradestudy.Run",
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="verifications",
    )
    test_log = models.ForeignKey(
        TestLog, on_delete=models.PROTECT, null=True, blank=True, related_name="verifications"
    )
    validation = models.ForeignKey(
        "tradestudy.ValidationRun",
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="verifications",
        help_text="a model validation whose NCCP or r is the measured value",
    )
    # PROTECT: evidence judged on an architecture must not turn, by the architecture's deletion,
    # into evidence that names none, which would count for every architecture.
    architecture = models.ForeignKey(
        "tradestudy.Architecture",
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="verifications",
        help_text="the architecture the evidence was judged on (its source's); empty for a "
        "scenario verdict or a test log of no architecture, which count for every architecture",
    )
    scenario = models.CharField(
        max_length=100, blank=True, help_text="the scenario run, by its fixtures/scenarios name"
    )
    scenario_sha256 = models.CharField(
        max_length=64, blank=True, help_text="SHA-256 of the scenario file as it was run"
    )
    simcore_version = models.CharField(
        max_length=50, blank=True, help_text="simcore version that ran the scenario"
    )
    results = models.JSONField(
        null=True, blank=True, help_text="the scenario's result object (expectations, trace)"
    )
    # Blank for scenario evidence, whose verdict is the scenario's own pass/fail.
    metric = models.CharField(max_length=50, validators=[validate_metric], blank=True)
    comparator = models.CharField(max_length=2, choices=Comparator, blank=True)
    threshold = models.FloatField(null=True, blank=True)
    unit = models.CharField(max_length=30, blank=True)
    measured_value = models.FloatField(null=True, blank=True)
    verdict = models.CharField(max_length=10, choices=Verdict)
    judged_at = models.DateTimeField(auto_now_add=True)
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True, related_name="+"
    )
    note = models.TextField(blank=True)

    project_path = "test_case__leg__project"

    class Meta:
        ordering = ["-judged_at", "-id"]
        constraints = [
            models.CheckConstraint(
                condition=models.Q(
                    run__isnull=False, test_log__isnull=True, validation__isnull=True, scenario=""
                )
                | models.Q(
                    run__isnull=True, test_log__isnull=False, validation__isnull=True, scenario=""
                )
                | models.Q(
                    run__isnull=True, test_log__isnull=True, validation__isnull=False, scenario=""
                )
                | (
                    models.Q(run__isnull=True, test_log__isnull=True, validation__isnull=True)
                    & ~models.Q(scenario="")
                ),
                name="verification_has_one_source",
                violation_error_message=(
                    "Evidence is either a run, a test log, a model validation or a scenario."
                ),
            )
        ]

    def __str__(self) -> str:
        return f"{self.test_case.identifier}: {self.verdict} ({self.criterion_text})"

    @property
    def criterion_text(self) -> str:
        if self.scenario:
            return f"scenario {self.scenario} passes"
        return f"{self.metric} {self.comparator} {self.threshold:g} {self.unit}".rstrip()

    @property
    def source(self) -> str:
        if self.scenario:
            return "scenario"
        if self.validation_id:
            return "validation"
        return "run" if self.run_id else "test_log"
