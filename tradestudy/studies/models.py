"""Studies and runs: the job rows the simulation pipeline works on.

A run freezes the spec it was asked for and records the simcore version that ran it, so its
results stay attached to the exact document simulated even if the architecture is edited later.
The database is the source of truth for job state; the broker only carries run ids (see
tradestudy.jobs for the claim protocol).
"""

from __future__ import annotations

import uuid

from django.conf import settings
from django.core.exceptions import ValidationError
from django.db import models

from evstudy.projects.models import project_field, unique_in_project
from simcore.strategies import STRATEGIES
from tradestudy.architectures.models import Architecture
from tradestudy.choices import (
    RunStatus,
    test_names,
)
from tradestudy.jobs.models import PROGRESS_VALIDATORS


class Study(models.Model):
    """Architectures x tests x strategies x regen settings; each combination is one run.

    ``status`` and ``progress`` are kept up to date from the runs by
    tradestudy.studies.services.refresh_study (progress is the share of runs finished).
    """

    uuid = models.UUIDField(default=uuid.uuid4, unique=True, editable=False)
    name = models.CharField(max_length=200, help_text="unique in the project")
    description = models.TextField(blank=True)
    architectures = models.ManyToManyField(Architecture, related_name="studies")
    tests = models.JSONField(default=list, blank=True, help_text='test names, e.g. ["udds"]')
    strategies = models.JSONField(
        default=list, blank=True, help_text="strategy names; empty: each spec's own strategy"
    )
    regen_options = models.JSONField(
        default=list, blank=True, help_text="[true, false]; empty: each spec's own setting"
    )
    status = models.CharField(
        max_length=20, choices=RunStatus, default=RunStatus.QUEUED, db_index=True
    )
    progress = models.PositiveSmallIntegerField(default=0, validators=PROGRESS_VALIDATORS)
    simcore_version = models.CharField(max_length=50, blank=True)
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True
    )
    created_at = models.DateTimeField(auto_now_add=True)
    started_at = models.DateTimeField(null=True, blank=True)
    finished_at = models.DateTimeField(null=True, blank=True)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["-created_at", "name"]
        verbose_name_plural = "studies"
        constraints = [
            models.UniqueConstraint(fields=["project", "name"], name="study_name_per_project"),
            models.CheckConstraint(
                condition=models.Q(progress__gte=0, progress__lte=100),
                name="study_progress_0_100",
            ),
        ]

    def __str__(self) -> str:
        return self.name

    def clean(self) -> None:
        super().clean()
        unique_in_project(self, "name")
        tests = self.tests if isinstance(self.tests, list) else None
        if tests is None or any(t not in test_names() for t in tests):
            raise ValidationError({"tests": f"must be a list of {', '.join(test_names())}"})
        strategies = self.strategies if isinstance(self.strategies, list) else None
        if strategies is None or any(s not in STRATEGIES for s in strategies):
            raise ValidationError({"strategies": f"must be a list of {', '.join(STRATEGIES)}"})
        regen = self.regen_options if isinstance(self.regen_options, list) else None
        if regen is None or any(not isinstance(r, bool) for r in regen):
            raise ValidationError({"regen_options": "must be a list of true/false"})

    @property
    def wall_time_s(self) -> float | None:
        if self.started_at is None or self.finished_at is None:
            return None
        return (self.finished_at - self.started_at).total_seconds()
