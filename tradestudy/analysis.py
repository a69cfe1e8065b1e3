"""Model validation and calibration as jobs: store a logged drive, check and queue a job, and
execute a claimed one (the claim protocol is tradestudy.jobs'; the numbers are simcore's).

- A validation runs the architecture's frozen spec on the logged speed trace
  (simcore.validation.validate) and stores NCCP, r, bias and errors per signal, and the
  overlays (time, logged, simulated) as one npz.
- A calibration fits whitelisted spec paths (simcore.parameters.CALIBRATION_PARAMETERS) to
  logged drives or measured cycle results (simcore.calibration.calibrate) and saves the fit as
  a new architecture, ``derived_from`` the original, which is never written to.

Submission checks everything it can before a row is written (ValidationError naming the field:
``log``, ``parameters``, ``bounds``, ``targets``), so a refused request leaves nothing behind.
"""

from __future__ import annotations

import datetime as dt
import math
from typing import Any

from django.core.exceptions import ValidationError
from django.db import IntegrityError, transaction
from django.utils import timezone

import simcore
from simcore.calibration import calibrate, parse_target
from simcore.logdata import AXLE_TORQUES, LOG_SIGNALS, SINGLE_UNIT_TORQUE, LoggedDrive
from simcore.parameters import CALIBRATION_PARAMETERS, get_value, resolve
from simcore.validation import validate
from tradestudy import jobs
from tradestudy.choices import RunStatus
from tradestudy.models import Architecture, CalibrationJob, DriveLog, RunSeries, ValidationRun

MAX_NFEV_LIMIT = 500


def _user(user: Any) -> Any:
    return user if getattr(user, "is_authenticated", False) else None


# ---------------------------------------------------------------------------------------------
# Logged drives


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
        uploaded_by=_user(user),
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


# ---------------------------------------------------------------------------------------------
# Validation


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
    if resample_s is not None and not (math.isfinite(resample_s) and resample_s > 0):
        raise ValidationError({"resample_s": "must be a number > 0"})
    job = ValidationRun(
        architecture=architecture,
        log=log,
        strategy=strategy,
        regen=regen,
        resample_s=resample_s,
        spec=document,
        simcore_version=jobs.simcore_version(),
        created_by=_user(user),
    )
    job.full_clean(exclude=["architecture", "log", "created_by"])
    job.save()
    transaction.on_commit(lambda: jobs.dispatch([job.id], "validation"))
    return job


def execute_validation(claim: jobs.Claim) -> bool:
    """Validate a claimed job and store its figures and overlays; False if the claim was lost."""
    job = ValidationRun.objects.select_related("log").get(id=claim.run_id)
    try:
        result = validate(
            job.spec, job.log.logged_drive(), job.strategy or None, job.regen, job.resample_s
        )
    except Exception as exc:
        return finish(ValidationRun, claim, error=_error_text(exc))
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
        [_shown(name, float(arrays[name][k])) for name in columns]
        for k in range(len(arrays.get("time_s", [])))
    ]
    return columns, rows


def _shown(name: str, value: float) -> float:
    # float32 values printed to the 7 digits they hold
    return value if name == "time_s" else float(f"{value:.7g}")


# ---------------------------------------------------------------------------------------------
# Calibration


def _number(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)


def check_parameters(document: dict, parameters: Any) -> list[str]:
    """The parameters as simcore reports them (axle-addressed paths); ValidationError names
    ``parameters`` for a path that is not whitelisted or not used by this document."""
    if not isinstance(parameters, list) or not parameters:
        raise ValidationError({"parameters": "name at least one parameter to fit"})
    paths = []
    for item in parameters:
        try:
            paths.append(resolve(item, document, CALIBRATION_PARAMETERS).path)
            get_value(document, item, CALIBRATION_PARAMETERS)
        except simcore.SimcoreInputError as exc:
            raise ValidationError({"parameters": str(exc)}) from None
    if len(set(paths)) != len(paths):
        raise ValidationError({"parameters": "a parameter is named twice"})
    return paths


def check_bounds(document: dict, paths: list[str], bounds: Any) -> dict[str, list[float]]:
    """``{path: [lower, upper]}`` for fitted paths, lower < upper, the start value inside."""
    if bounds is None:
        return {}
    if not isinstance(bounds, dict):
        raise ValidationError({"bounds": "must be an object of path: [lower, upper]"})
    out = {}
    for key, pair in bounds.items():
        try:
            path = resolve(key, document, CALIBRATION_PARAMETERS).path
        except simcore.SimcoreInputError as exc:
            raise ValidationError({"bounds": str(exc)}) from None
        if path not in paths:
            raise ValidationError({"bounds": f"{key!r} is not a fitted parameter"})
        if not isinstance(pair, list) or len(pair) != 2 or not all(map(_number, pair)):
            raise ValidationError({"bounds": f"{key}: must be [lower, upper], two numbers"})
        lower, upper = float(pair[0]), float(pair[1])
        if not lower < upper:
            raise ValidationError({"bounds": f"{key}: lower ({lower:g}) must be below upper"})
        start = get_value(document, path, CALIBRATION_PARAMETERS)
        if not lower <= start <= upper:
            raise ValidationError(
                {"bounds": f"{key}: the value now, {start:g}, is outside [{lower:g}, {upper:g}]"}
            )
        out[path] = [lower, upper]
    return out


def check_targets(document: dict, targets: Any, *, project_id: int) -> list[dict]:
    """Targets as stored: logs by DriveLog id (which must exist in the architecture's project
    ``project_id`` and fit the vehicle), or measured results as simcore.calibration.parse_target
    reads them."""
    if not isinstance(targets, list) or not targets:
        raise ValidationError({"targets": "give at least one target"})
    out = []
    for i, target in enumerate(targets):
        where = f"targets[{i}]"
        if not isinstance(target, dict):
            raise ValidationError({"targets": f"{where}: must be an object"})
        if "log" in target:
            unknown = sorted(set(target) - {"log", "signals", "sigma"})
            if unknown:
                raise ValidationError({"targets": f"{where}: unknown key {unknown[0]!r}"})
            log_id = target["log"]
            log = (
                DriveLog.objects.filter(pk=log_id, project_id=project_id).first()
                if isinstance(log_id, int) and not isinstance(log_id, bool)
                else None
            )
            if log is None:
                raise ValidationError({"targets": f"{where}: no drive log {log_id!r}"})
            check_log_fits(document, log, field="targets")
            signals = target.get("signals")
            if signals is not None and (
                not isinstance(signals, list) or any(s not in log.signals for s in signals)
            ):
                raise ValidationError(
                    {"targets": f"{where}: signals must be among {', '.join(log.signals)}"}
                )
            sigma = target.get("sigma")
            if sigma is not None and (
                not isinstance(sigma, dict)
                or any(s not in log.signals or not _number(v) or v <= 0 for s, v in sigma.items())
            ):
                raise ValidationError(
                    {"targets": f"{where}: sigma must map logged signals to numbers > 0"}
                )
            out.append({"log": log.pk, "signals": signals, "sigma": sigma})
            continue
        if "value" in target and not _number(target["value"]):
            raise ValidationError({"targets": f"{where}: value must be a number"})
        if target.get("sigma") is not None and not _number(target["sigma"]):
            raise ValidationError({"targets": f"{where}: sigma must be a number"})
        try:
            parse_target(target)
        except simcore.SimcoreInputError as exc:
            raise ValidationError({"targets": f"{where}: {exc}"}) from None
        out.append(dict(target))
    return out


def submit_calibration(
    architecture: Architecture,
    parameters: Any,
    targets: Any,
    bounds: Any = None,
    strategy: str = "",
    regen: bool | None = None,
    *,
    max_nfev: int = 60,
    name: str = "",
    user: Any = None,
) -> CalibrationJob:
    """Check and queue a calibration; dispatched once the transaction commits."""
    document = architecture.to_spec()
    paths = check_parameters(document, parameters)
    checked_bounds = check_bounds(document, paths, bounds)
    checked_targets = check_targets(document, targets, project_id=architecture.project_id)
    if not 1 <= max_nfev <= MAX_NFEV_LIMIT:
        raise ValidationError({"max_nfev": f"must lie within 1-{MAX_NFEV_LIMIT}"})
    if name and Architecture.objects.filter(project_id=architecture.project_id, name=name).exists():
        raise ValidationError(
            {"name": "an architecture with this name already exists in the project"}
        )
    job = CalibrationJob(
        architecture=architecture,
        parameters=paths,
        targets=checked_targets,
        bounds=checked_bounds or None,
        strategy=strategy,
        regen=regen,
        max_nfev=max_nfev,
        name=name,
        spec=document,
        simcore_version=jobs.simcore_version(),
        created_by=_user(user),
    )
    job.full_clean(exclude=["architecture", "created_by", "calibrated_architecture"])
    job.save()
    transaction.on_commit(lambda: jobs.dispatch([job.id], "calibration"))
    return job


def _simcore_targets(stored: list[dict]) -> list[dict]:
    out = []
    for target in stored:
        if "log" in target:
            log = DriveLog.objects.filter(pk=target["log"]).first()
            if log is None:
                raise simcore.SimcoreInputError(f"targets: drive log {target['log']} is gone")
            item: dict[str, Any] = {"log": log.logged_drive()}
            if target.get("signals"):
                item["signals"] = target["signals"]
            if target.get("sigma"):
                item["sigma"] = target["sigma"]
            out.append(item)
        else:
            out.append(target)
    return out


def calibrated_name(
    original: str, today: dt.date, requested: str = "", *, project_id: int | None = None
) -> str:
    """``<name> (calibrated YYYY-MM-DD)``, numbered when that name is taken in the project."""
    if requested:
        return requested
    base = f"{original} (calibrated {today.isoformat()})"
    name, n = base, 2
    while Architecture.objects.filter(project_id=project_id, name=name).exists():
        name, n = f"{base} #{n}", n + 1
    return name


def execute_calibration(claim: jobs.Claim) -> bool:
    """Fit a claimed calibration; on success save the new architecture in the same transaction
    as the job's results. False if the claim was lost."""
    job = CalibrationJob.objects.select_related("architecture").get(id=claim.run_id)
    try:
        result = calibrate(
            job.spec,
            job.parameters,
            _simcore_targets(job.targets),
            bounds={path: tuple(pair) for path, pair in (job.bounds or {}).items()},
            strategy=job.strategy or None,
            regen=job.regen,
            max_nfev=job.max_nfev,
            date=timezone.localdate(),
            on_progress=lambda percent: jobs.report_progress(claim, percent, CalibrationJob),
        )
    except Exception as exc:
        return finish(CalibrationJob, claim, error=_error_text(exc))

    def save_version() -> dict:
        from tradestudy.services import architecture_from_spec

        document = dict(result.document)
        document["name"] = calibrated_name(
            job.architecture.name,
            timezone.localdate(),
            job.name,
            project_id=job.architecture.project_id,
        )
        version = architecture_from_spec(document, project=job.architecture.project_id)
        version.derived_from = job.architecture
        version.save(update_fields=["derived_from"])
        return {"calibrated_architecture": version}

    try:
        return finish(
            CalibrationJob,
            claim,
            results=result.to_dict(include_document=False),
            on_success=save_version,
        )
    except (ValidationError, simcore.SimcoreInputError, IntegrityError) as exc:
        return finish(CalibrationJob, claim, error=f"the fitted architecture is refused: {exc}")


# ---------------------------------------------------------------------------------------------
# Finishing a claimed job


def _error_text(exc: Exception) -> str:
    from celery.exceptions import SoftTimeLimitExceeded
    from django.conf import settings

    if isinstance(exc, simcore.SimcoreInputError):
        return str(exc)
    if isinstance(exc, SoftTimeLimitExceeded):
        return f"time limit of {settings.SIMULATION_TIME_LIMIT_S} s exceeded"
    # a simcore bug must fail this job, not the worker
    return f"{exc.__class__.__name__}: {exc}"


def finish(
    model: type,
    claim: jobs.Claim,
    *,
    error: str = "",
    results: dict | None = None,
    on_success: Any = None,
    **fields: Any,
) -> bool:
    """Store the outcome of the attempt holding ``claim``, all or nothing.

    ``on_success()`` runs inside the transaction, after the claim is confirmed, and returns
    more fields to store (a calibration's new architecture), so a lost claim creates nothing.
    """
    now = timezone.now()
    with transaction.atomic():
        row = (
            model.objects.select_for_update()
            .filter(id=claim.run_id, claim_token=claim.token, status=RunStatus.RUNNING)
            .values("started_at")
            .first()
        )
        if row is None:
            return False
        if error:
            values = {"status": RunStatus.FAILED, "results": None}
        else:
            values = {"status": RunStatus.SUCCEEDED, "results": results, **fields}
            if on_success is not None:
                values.update(on_success())
        started = row["started_at"] or now
        model.objects.filter(id=claim.run_id).update(
            error=error,
            progress=100,
            finished_at=now,
            wall_time_s=(now - started).total_seconds(),
            **values,
        )
    return True
