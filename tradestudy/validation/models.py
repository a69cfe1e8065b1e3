"""Model validation against logged data: the uploaded logs and the validation job.

A logged drive is kept as one compressed npz (time in float64, the rest in float32, as run
series are), which holds what the logger measured at a fraction of the CSV's size. A validation
(like a calibration, tradestudy.calibration.models) is a Job: it goes through the claim protocol
of tradestudy.jobs like runs do and freezes the architecture's spec when it is queued.
"""

from __future__ import annotations

import numpy as np
from django.conf import settings
from django.db import models

from evstudy.projects.models import project_field
from simcore.logdata import LoggedDrive
from tradestudy.architectures.models import Architecture
from tradestudy.jobs.models import Job, RunSeries


class DriveLog(models.Model):
    """A logged drive (speed trace and powertrain signals) uploaded as CSV."""

    name = models.CharField(max_length=200)
    description = models.TextField(blank=True)
    architecture = models.ForeignKey(
        Architecture,
        on_delete=models.SET_NULL,
        null=True,
        blank=True,
        related_name="drive_logs",
        help_text="the vehicle the drive was logged on, if it is one of the architectures",
    )
    file_name = models.CharField(max_length=255, blank=True)
    samples = models.PositiveIntegerField()
    duration_s = models.FloatField()
    signals = models.JSONField(
        default=list, blank=True, help_text='the logged signals, e.g. ["battery_current_a"]'
    )
    names = models.JSONField(help_text="array names in storage order")
    data = models.BinaryField(help_text="numpy savez_compressed archive")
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

    @classmethod
    def from_logged_drive(cls, log: LoggedDrive, **fields) -> DriveLog:
        """An unsaved row holding ``log``."""
        arrays = {"time_s": log.time_s, "speed_mps": log.speed_mps, "grade": log.grade}
        arrays.update(log.signals)
        return cls(
            name=fields.pop("name", log.name),
            samples=int(log.time_s.size),
            duration_s=log.duration_s,
            signals=list(log.signals),
            names=list(arrays),
            data=RunSeries.pack(arrays),
            **fields,
        )

    def logged_drive(self) -> LoggedDrive:
        """The stored drive as simcore reads it (every array in float64)."""
        arrays = {
            k: np.asarray(v, np.float64) for k, v in RunSeries.unpack(self.data, self.names).items()
        }
        return LoggedDrive(
            name=self.name,
            time_s=arrays["time_s"],
            speed_mps=arrays["speed_mps"],
            grade=arrays["grade"],
            signals={name: arrays[name] for name in self.signals},
        )


class ValidationRun(Job):
    """The architecture run on a logged drive's speed trace, compared signal by signal.

    ``results`` is simcore.validation's ValidationResult.to_dict without the overlays; the
    overlays (time, and each signal logged and simulated) are one npz in ``overlays``.
    """

    architecture = models.ForeignKey(
        Architecture, on_delete=models.PROTECT, related_name="validations"
    )
    log = models.ForeignKey(DriveLog, on_delete=models.PROTECT, related_name="validations")
    resample_s = models.FloatField(
        null=True, blank=True, help_text="run on a uniform step of this many s; blank: the log's"
    )
    results = models.JSONField(null=True, blank=True, help_text="NCCP and r per signal, ...")
    overlay_names = models.JSONField(null=True, blank=True)
    overlays = models.BinaryField(null=True, blank=True, help_text="numpy savez_compressed")

    project_path = "architecture__project"

    class Meta(Job.Meta):
        constraints = [
            models.CheckConstraint(
                condition=models.Q(progress__gte=0, progress__lte=100),
                name="validation_progress_0_100",
            )
        ]

    def __str__(self) -> str:
        return f"{self.architecture} on {self.log} ({self.status})"

    @property
    def figures(self) -> dict:
        return (self.results or {}).get("figures") or {}

    def overlay_arrays(self) -> dict[str, np.ndarray]:
        """``time_s`` and ``<signal>.logged`` / ``<signal>.simulated`` per signal."""
        if self.overlays is None or not self.overlay_names:
            return {}
        return RunSeries.unpack(self.overlays, self.overlay_names)
