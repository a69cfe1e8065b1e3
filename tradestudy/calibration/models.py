"""The calibration job: spec parameters fitted to logged drives or measured figures."""

from __future__ import annotations

from django.db import models

from tradestudy.architectures.models import Architecture
from tradestudy.jobs.models import Job


class CalibrationJob(Job):
    """A fit of whitelisted spec parameters to logged drives or measured cycle results.

    ``targets`` are as submitted, logs by DriveLog id (``{"log": 3, "signals": [...], "sigma":
    {...}}``) or measured results (``{"test": "udds", "metric": "energy_kwh_per_100mi",
    "value": 23.1}``). On success the fitted document is saved as a new architecture
    (``calibrated_architecture``, whose ``derived_from`` is ``architecture``).
    """

    architecture = models.ForeignKey(
        Architecture, on_delete=models.PROTECT, related_name="calibrations"
    )
    parameters = models.JSONField(help_text="dotted spec paths, e.g. body.drag_coefficient")
    targets = models.JSONField(help_text="logged drives by id, or measured cycle results")
    bounds = models.JSONField(null=True, blank=True, help_text="path -> [lower, upper]")
    max_nfev = models.PositiveSmallIntegerField(default=60, help_text="most residual evaluations")
    name = models.CharField(
        max_length=200,
        blank=True,
        help_text="of the new architecture; blank: '<name> (calibrated <date>)'",
    )
    results = models.JSONField(
        null=True, blank=True, help_text="fitted values, sigma, correlation, fit before/after"
    )
    calibrated_architecture = models.ForeignKey(
        Architecture,
        on_delete=models.SET_NULL,
        null=True,
        blank=True,
        related_name="calibrated_by",
    )

    project_path = "architecture__project"

    class Meta(Job.Meta):
        constraints = [
            models.CheckConstraint(
                condition=models.Q(progress__gte=0, progress__lte=100),
                name="calibration_progress_0_100",
            )
        ]

    def __str__(self) -> str:
        return f"calibration of {self.architecture} ({self.status})"
