"""Evidence: a simulation run or an uploaded test log attached to a test case, with its verdict.

The criterion (metric, comparator, threshold) is copied at the time of judging, so a verdict
shows what it was judged against even after the test case changes; the change makes the
evidence stale (requirements_db.services.staleness).
"""

from __future__ import annotations

from django.conf import settings
from django.db import models

from requirements_db.choices import Comparator, Verdict

from .requirements import METRIC_CHOICES, TestCase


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
    metric = models.CharField(max_length=50, choices=METRIC_CHOICES)
    comparator = models.CharField(max_length=2, choices=Comparator)
    threshold = models.FloatField()
    unit = models.CharField(max_length=30, blank=True)
    measured_value = models.FloatField(null=True, blank=True)
    verdict = models.CharField(max_length=10, choices=Verdict)
    judged_at = models.DateTimeField(auto_now_add=True)
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True, related_name="+"
    )
    note = models.TextField(blank=True)

    class Meta:
        ordering = ["-judged_at", "-id"]
        constraints = [
            models.CheckConstraint(
                condition=models.Q(run__isnull=False, test_log__isnull=True)
                | models.Q(run__isnull=True, test_log__isnull=False),
                name="verification_has_one_source",
                violation_error_message="Evidence is either a run or a test log.",
            )
        ]

    def __str__(self) -> str:
        return f"{self.test_case.identifier}: {self.verdict} ({self.criterion_text})"

    @property
    def criterion_text(self) -> str:
        return f"{self.metric} {self.comparator} {self.threshold:g} {self.unit}".rstrip()

    @property
    def source(self) -> str:
        return "run" if self.run_id else "test_log"
