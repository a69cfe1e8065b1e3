"""The abstract job: what a run, a validation and a calibration share (tradestudy.jobs)."""

from __future__ import annotations

import uuid

from django.conf import settings
from django.core.validators import MaxValueValidator, MinValueValidator
from django.db import models

from tradestudy.choices import RunStatus, validate_strategy

PROGRESS_VALIDATORS = [MinValueValidator(0), MaxValueValidator(100)]


class Job(models.Model):
    """What every job (a run, a validation, a calibration) is: its state, the claim protocol's
    fields (tradestudy.jobs: every claim draws a new token, and only the holder of the current
    token may report progress or store results), the spec frozen at submission and the
    controller overrides."""

    id = models.UUIDField(primary_key=True, default=uuid.uuid4, editable=False)
    strategy = models.CharField(
        max_length=10, validators=[validate_strategy], blank=True, help_text="blank: the spec's own"
    )
    regen = models.BooleanField(null=True, blank=True, help_text="blank: the spec's own")
    status = models.CharField(
        max_length=20, choices=RunStatus, default=RunStatus.QUEUED, db_index=True
    )
    progress = models.PositiveSmallIntegerField(default=0, validators=PROGRESS_VALIDATORS)
    error = models.TextField(blank=True)
    spec = models.JSONField(help_text="the vehicle-spec/1 document as simulated")
    simcore_version = models.CharField(max_length=50, blank=True)
    created_at = models.DateTimeField(auto_now_add=True)
    started_at = models.DateTimeField(null=True, blank=True)
    finished_at = models.DateTimeField(null=True, blank=True)
    wall_time_s = models.FloatField(
        null=True, blank=True, help_text="start of the last attempt to finish, s"
    )
    attempts = models.PositiveSmallIntegerField(default=0, help_text="claims so far")
    claim_token = models.UUIDField(null=True, blank=True, editable=False)
    claimed_at = models.DateTimeField(null=True, blank=True)
    worker = models.CharField(
        max_length=200, blank=True, help_text="host:pid of the process holding the claim"
    )
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.SET_NULL, null=True, blank=True, related_name="+"
    )

    class Meta:
        abstract = True
        ordering = ["-created_at"]

    @property
    def is_finished(self) -> bool:
        return self.status in (RunStatus.SUCCEEDED, RunStatus.FAILED)
