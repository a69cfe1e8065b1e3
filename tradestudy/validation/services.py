"""Model validation as a job: store a logged drive, check and queue a validation, and execute a
claimed one (the claim protocol is :mod:`tradestudy.jobs`'; the numbers are simcore's).

A validation runs the architecture's frozen spec on the logged speed trace
(simcore.validation.validate) and stores NCCP, r, bias and errors per signal, and the overlays
(time, logged, simulated) as one npz. Submission checks everything it can before a row is
written (ValidationError naming the field: ``log``), so a refused request leaves nothing behind.
"""

from __future__ import annotations

import math
from typing import Any

from django.core.exceptions import ValidationError
from django.db import transaction

import simcore
from simcore.logdata import AXLE_TORQUES, LOG_SIGNALS, SINGLE_UNIT_TORQUE, LoggedDrive
from simcore.validation import validate
from tradestudy.jobs import transport
from tradestudy.jobs.claims import Claim, error_text, finish
from tradestudy.jobs.kinds import JobKind, register
from tradestudy.models import Architecture, DriveLog, RunSeries, ValidationRun


def user_or_none(user: Any) -> Any:
    return user if getattr(user, "is_authenticated", False) else None


def store_drive_log(
    log: LoggedDrive,
    *,
    architecture: Architecture | None = None,
    description: str = "",
    file_name: str = "",
    user: Any = None,
    project: Any = None,
) -> DriveLog:
    """Save a parsed logged drive (simcore.logdata.parse_log_csv) compactly, in ``project``
    (a Project or an id; default the architecture's, else the default project)."""
    if project is None and architecture is not None:
        project = architecture.project_id
    extra = {}
    if project is not None:
        extra["project_id"] = getattr(project, "pk", project)
    row = DriveLog.from_logged_drive(
        log,
        **extra,
        architecture=architecture,
        description=description,
        file_name=file_name[:255],
        uploaded_by=user_or_none(user),
    )
    row.full_clean(exclude=["architecture", "uploaded_by"])
    row.save()
    return row


def check_log_fits(document: dict, log: DriveLog, field: str = "log") -> None:
    """Refuse a log whose torque signals name a drive unit the architecture does not have
    (simcore would fail the job with the same reason; this says it before queueing)."""
    axles = [unit.get("axle") for unit in document.get("drive_units", [])]
    for signal in log.signals:
        if signal == SINGLE_UNIT_TORQUE and len(axles) != 1:
            raise ValidationError(
                {
                    field: f"{log.name}: motor_torque_nm is for a vehicle with one drive unit; "
                    f"this one has {len(axles)} (log motor_torque_front_nm and "
                    "motor_torque_rear_nm)"
                }
            )
        if signal in AXLE_TORQUES and signal.split("_")[2] not in axles:
            raise ValidationError(
                {field: f"{log.name}: {signal} logged but the vehicle has no such drive unit"}
            )
    if not log.signals:
        raise ValidationError(
            {field: f"{log.name} logs no signal to compare (one of {', '.join(LOG_SIGNALS)})"}
        )


# The shortest resample step a validation runs on: one a log's time base could use.
MIN_RESAMPLE_S = 1e-6


def resample_problem(resample_s: float | None) -> str | None:
    """Why ``resample_s`` cannot be a validation's resample step (None: the log's own)."""
    if resample_s is not None and not (math.isfinite(resample_s) and resample_s >= MIN_RESAMPLE_S):
        return f"must be a number of at least {MIN_RESAMPLE_S:g} s"
    return None


def submit_validation(
    architecture: Architecture,
    log: DriveLog,
    strategy: str = "",
    regen: bool | None = None,
    resample_s: float | None = None,
    *,
    user: Any = None,
) -> ValidationRun:
    """Queue a validation of ``architecture`` on ``log``; dispatched once the transaction
    commits."""
    document = architecture.to_spec()
    check_log_fits(document, log)
    problem = resample_problem(resample_s)
    if problem:
        raise ValidationError({"resample_s": problem})
    job = ValidationRun(
        architecture=architecture,
        log=log,
        strategy=strategy,
        regen=regen,
        resample_s=resample_s,
        spec=document,
        simcore_version=simcore.__version__,
        created_by=user_or_none(user),
    )
    job.full_clean(exclude=["architecture", "log", "created_by"])
    job.save()
    transaction.on_commit(lambda: transport.dispatch([job.id], "validation"))
    return job


def execute_validation(claim: Claim) -> bool:
    """Validate a claimed job and store its figures and overlays; False if the claim was lost."""
    job = ValidationRun.objects.select_related("log").get(id=claim.run_id)
    try:
        result = validate(
            job.spec, job.log.logged_drive(), job.strategy or None, job.regen, job.resample_s
        )
    except Exception as exc:
        return finish(ValidationRun, claim, error=error_text(exc))
    arrays = {"time_s": result.time_s}
    for name, comparison in result.signals.items():
        arrays[f"{name}.logged"] = comparison.logged
        arrays[f"{name}.simulated"] = comparison.simulated
    return finish(
        ValidationRun,
        claim,
        results=result.to_dict(overlays=False),
        overlay_names=list(arrays),
        overlays=RunSeries.pack(arrays),
    )


def overlay_table(job: ValidationRun) -> tuple[list[str], list[list[float]]]:
    """The overlays as CSV columns and rows: time_s, then each signal logged and simulated."""
    arrays = job.overlay_arrays()
    columns = list(arrays)
    rows = [
        [shown_value(name, float(arrays[name][k])) for name in columns]
        for k in range(len(arrays.get("time_s", [])))
    ]
    return columns, rows


def shown_value(name: str, value: float) -> float:
    # float32 values printed to the 7 digits they hold
    return value if name == "time_s" else float(f"{value:.7g}")


register(JobKind("validation", ValidationRun, lambda claim: execute_validation(claim)))
