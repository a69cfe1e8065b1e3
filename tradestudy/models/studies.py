"""Studies and runs: the rows the job pipeline works on.

A run freezes the spec it was asked for, so its results stay attached to the exact document
simulated even if the architecture is edited later.
"""

from __future__ import annotations

import uuid

from django.conf import settings
from django.core.exceptions import ValidationError
from django.core.validators import MaxValueValidator, MinValueValidator
from django.db import models

from simcore.spec import STRATEGIES
from tradestudy.choices import STRATEGY_CHOICES, RunStatus, SimTest

from .architecture import Architecture


class Study(models.Model):
    """Architectures x tests x strategies x regen settings; each combination is one run."""

    name = models.CharField(max_length=200, unique=True)
    description = models.TextField(blank=True)
    architectures = models.ManyToManyField(Architecture, related_name="studies")
    tests = models.JSONField(default=list, blank=True, help_text='test names, e.g. ["udds"]')
    strategies = models.JSONField(
        default=list, blank=True, help_text="strategy names; empty: each spec's own strategy"
    )
    regen_options = models.JSONField(
        default=list, blank=True, help_text="[true, false]; empty: each spec's own setting"
    )
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True
    )
    created_at = models.DateTimeField(auto_now_add=True)

    class Meta:
        ordering = ["-created_at", "name"]
        verbose_name_plural = "studies"

    def __str__(self) -> str:
        return self.name

    def clean(self) -> None:
        super().clean()
        tests = self.tests if isinstance(self.tests, list) else None
        if tests is None or any(t not in SimTest.values for t in tests):
            raise ValidationError({"tests": f"must be a list of {', '.join(SimTest.values)}"})
        strategies = self.strategies if isinstance(self.strategies, list) else None
        if strategies is None or any(s not in STRATEGIES for s in strategies):
            raise ValidationError({"strategies": f"must be a list of {', '.join(STRATEGIES)}"})
        regen = self.regen_options if isinstance(self.regen_options, list) else None
        if regen is None or any(not isinstance(r, bool) for r in regen):
            raise ValidationError({"regen_options": "must be a list of true/false"})


class Run(models.Model):
    """One simulation of one architecture on one test."""

    id = models.UUIDField(primary_key=True, default=uuid.uuid4, editable=False)
    study = models.ForeignKey(
        Study, on_delete=models.CASCADE, null=True, blank=True, related_name="runs"
    )
    architecture = models.ForeignKey(Architecture, on_delete=models.PROTECT, related_name="runs")
    test = models.CharField(max_length=20, choices=SimTest)
    strategy = models.CharField(
        max_length=10, choices=STRATEGY_CHOICES, blank=True, help_text="blank: the spec's own"
    )
    regen = models.BooleanField(null=True, blank=True, help_text="blank: the spec's own")
    status = models.CharField(
        max_length=20, choices=RunStatus, default=RunStatus.QUEUED, db_index=True
    )
    progress = models.PositiveSmallIntegerField(
        default=0, validators=[MinValueValidator(0), MaxValueValidator(100)]
    )
    created_at = models.DateTimeField(auto_now_add=True)
    started_at = models.DateTimeField(null=True, blank=True)
    finished_at = models.DateTimeField(null=True, blank=True)
    error = models.TextField(blank=True)
    results = models.JSONField(null=True, blank=True, help_text="simcore's figures for the test")
    spec = models.JSONField(help_text="the vehicle-spec/1 document as simulated")
    simcore_version = models.CharField(max_length=50, blank=True)

    class Meta:
        ordering = ["-created_at"]
        constraints = [
            models.CheckConstraint(
                condition=models.Q(progress__gte=0, progress__lte=100),
                name="run_progress_0_100",
            )
        ]

    def __str__(self) -> str:
        strategy = self.strategy or "spec strategy"
        return f"{self.architecture} / {self.test} / {strategy} ({self.status})"

    @property
    def wall_time_s(self) -> float | None:
        if self.started_at is None or self.finished_at is None:
            return None
        return (self.finished_at - self.started_at).total_seconds()
