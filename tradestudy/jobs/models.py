"""The job models: the abstract Job (what a run, a validation and a calibration share), a
simulation Run with its time series (RunSeries), and the Idempotency-Key of a submission."""

from __future__ import annotations

import io
import uuid

import numpy as np
from django.conf import settings
from django.core.exceptions import ValidationError
from django.core.validators import MaxValueValidator, MinValueValidator
from django.db import models

from tradestudy.architectures.models import Architecture
from tradestudy.choices import (
    CYCLE_TEST,
    RunStatus,
    validate_run_test,
    validate_strategy,
)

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


class Run(Job):
    """One simulation of one architecture on one test (a :class:`Job`)."""

    study = models.ForeignKey(
        "tradestudy.Study", on_delete=models.CASCADE, null=True, blank=True, related_name="runs"
    )
    sweep = models.ForeignKey(
        "tradestudy.Sweep", on_delete=models.CASCADE, null=True, blank=True, related_name="runs"
    )
    point_index = models.PositiveIntegerField(
        null=True, blank=True, help_text="the sweep point this run is part of"
    )
    point_values = models.JSONField(
        null=True, blank=True, help_text="the swept parameters' values at this point"
    )
    architecture = models.ForeignKey(Architecture, on_delete=models.PROTECT, related_name="runs")
    test = models.CharField(max_length=20, validators=[validate_run_test])
    cycle = models.ForeignKey(
        "tradestudy.DriveCycle",
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="runs",
        help_text="the library cycle a 'cycle' run simulates",
    )
    cycle_trace = models.JSONField(
        null=True,
        blank=True,
        help_text="the cycle as simulated: name, time_s, speed_mps, grade (frozen at submission)",
    )
    results = models.JSONField(null=True, blank=True, help_text="simcore's figures for the test")

    project_path = "architecture__project"

    class Meta(Job.Meta):
        constraints = [
            models.CheckConstraint(
                condition=models.Q(progress__gte=0, progress__lte=100),
                name="run_progress_0_100",
            )
        ]

    def __str__(self) -> str:
        strategy = self.strategy or "spec strategy"
        return f"{self.architecture} / {self.test_label} / {strategy} ({self.status})"

    @property
    def test_label(self) -> str:
        """The test, or for a cycle run the cycle's name."""
        if self.test == CYCLE_TEST and self.cycle_trace:
            return f"cycle {self.cycle_trace.get('name', '')}"
        return self.test

    def clean(self) -> None:
        super().clean()
        if (self.test == CYCLE_TEST) != (self.cycle_trace is not None):
            raise ValidationError({"cycle": "a run has a cycle exactly when its test is 'cycle'"})


class RunSeries(models.Model):
    """The time series of one part of a run (the run's test, or one test of ``all``/``range``).

    Stored as one compressed npz: ``time_s`` in float64 (the procedures' grids have 1 us steps
    that float32 would merge), every other series in float32, which holds the simulation's
    precision for speeds, torques and powers at a quarter of the JSON size. Nothing is
    downsampled. Sample series have ``samples`` values, per-step series ``samples - 1``.
    """

    run = models.ForeignKey(Run, on_delete=models.CASCADE, related_name="series")
    part = models.CharField(max_length=20, help_text="the test these series come from")
    samples = models.PositiveIntegerField()
    names = models.JSONField(help_text="series names in storage order")
    data = models.BinaryField(help_text="numpy savez_compressed archive")

    project_path = "run__architecture__project"

    class Meta:
        ordering = ["run", "part"]
        verbose_name_plural = "run series"
        constraints = [
            models.UniqueConstraint(fields=["run", "part"], name="run_series_unique_part")
        ]

    def __str__(self) -> str:
        return f"{self.run_id} / {self.part} ({self.samples} samples)"

    @staticmethod
    def pack(arrays: dict[str, np.ndarray]) -> bytes:
        """Compress named arrays: time_s as float64, the rest as float32."""
        buffer = io.BytesIO()
        typed = {
            name: np.asarray(values, dtype=np.float64 if name == "time_s" else np.float32)
            for name, values in arrays.items()
        }
        np.savez_compressed(buffer, **typed)
        return buffer.getvalue()

    @staticmethod
    def unpack(data: bytes, names: list[str]) -> dict[str, np.ndarray]:
        """The arrays of a :meth:`pack` archive, in ``names`` order."""
        with np.load(io.BytesIO(bytes(data)), allow_pickle=False) as archive:
            return {name: archive[name] for name in names}

    def arrays(self) -> dict[str, np.ndarray]:
        """The stored series by name, in storage order."""
        return self.unpack(self.data, self.names)


class IdempotencyKey(models.Model):
    """A client's Idempotency-Key and the job its first request created.

    The unique (user, key) constraint is what makes concurrent duplicates safe: the second
    insert waits for the first transaction and then fails, and its request returns the job
    the first one created.
    """

    user = models.ForeignKey(settings.AUTH_USER_MODEL, on_delete=models.CASCADE, related_name="+")
    key = models.CharField(max_length=255)
    endpoint = models.CharField(
        max_length=50, help_text="runs, studies, sweeps, validations or calibrations"
    )
    fingerprint = models.CharField(max_length=64, help_text="SHA-256 of the request body")
    run = models.ForeignKey(Run, on_delete=models.CASCADE, null=True, blank=True, related_name="+")
    study = models.ForeignKey(
        "tradestudy.Study", on_delete=models.CASCADE, null=True, blank=True, related_name="+"
    )
    sweep = models.ForeignKey(
        "tradestudy.Sweep", on_delete=models.CASCADE, null=True, blank=True, related_name="+"
    )
    validation = models.ForeignKey(
        "tradestudy.ValidationRun",
        on_delete=models.CASCADE,
        null=True,
        blank=True,
        related_name="+",
    )
    calibration = models.ForeignKey(
        "tradestudy.CalibrationJob",
        on_delete=models.CASCADE,
        null=True,
        blank=True,
        related_name="+",
    )
    created_at = models.DateTimeField(auto_now_add=True)

    class Meta:
        ordering = ["-created_at"]
        constraints = [
            models.UniqueConstraint(fields=["user", "key"], name="idempotency_key_unique_per_user")
        ]

    def __str__(self) -> str:
        return f"{self.user_id}: {self.key}"
