"""Parameter sweeps: one or two spec parameters over values, each point a set of runs.

The points are Run rows (``sweep``, ``point_index``, ``point_values``) whose frozen spec is
the point's document, so they go through the same job pipeline, recovery and downloads as any
run; the sweep's status and progress (the share of points finished) follow from them
(tradestudy.sweeps.services.refresh_sweep).
"""

from __future__ import annotations

import uuid

from django.conf import settings
from django.db import models

from tradestudy.architectures.models import Architecture
from tradestudy.choices import RunStatus, validate_strategy
from tradestudy.studies.models import PROGRESS_VALIDATORS


class Sweep(models.Model):
    """An architecture with one or two parameters swept, the tests run at every point and the
    two figures whose Pareto front is wanted."""

    uuid = models.UUIDField(default=uuid.uuid4, unique=True, editable=False)
    name = models.CharField(max_length=200, unique=True)
    description = models.TextField(blank=True)
    architecture = models.ForeignKey(Architecture, on_delete=models.PROTECT, related_name="sweeps")
    parameters = models.JSONField(
        help_text='[{"path": "body.mass_kg", "values": [2300, 2400]}], one or two'
    )
    tests = models.JSONField(help_text='test names run at every point, e.g. ["ivm60", "udds"]')
    strategy = models.CharField(
        max_length=10, validators=[validate_strategy], blank=True, help_text="blank: the spec's own"
    )
    regen = models.BooleanField(null=True, blank=True, help_text="blank: the spec's own")
    objectives = models.JSONField(
        null=True,
        blank=True,
        help_text='figures of the Pareto front: [["range_adjusted_mi", "max"], ["ivm60_s", "min"]]',
    )
    status = models.CharField(
        max_length=20, choices=RunStatus, default=RunStatus.QUEUED, db_index=True
    )
    progress = models.PositiveSmallIntegerField(default=0, validators=PROGRESS_VALIDATORS)
    points = models.PositiveIntegerField(default=0, help_text="number of points")
    simcore_version = models.CharField(max_length=50, blank=True)
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True, related_name="+"
    )
    created_at = models.DateTimeField(auto_now_add=True)
    submitted_at = models.DateTimeField(null=True, blank=True)
    started_at = models.DateTimeField(null=True, blank=True)
    finished_at = models.DateTimeField(null=True, blank=True)

    project_path = "architecture__project"

    class Meta:
        ordering = ["-created_at", "name"]
        constraints = [
            models.CheckConstraint(
                condition=models.Q(progress__gte=0, progress__lte=100),
                name="sweep_progress_0_100",
            )
        ]

    def __str__(self) -> str:
        return self.name

    @property
    def wall_time_s(self) -> float | None:
        """From submission to the last point finished (what a user waits)."""
        if self.submitted_at is None or self.finished_at is None:
            return None
        return (self.finished_at - self.submitted_at).total_seconds()
