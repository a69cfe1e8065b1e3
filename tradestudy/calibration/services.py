"""Calibration as a job: check and queue a calibration, and execute a claimed one.

A calibration fits whitelisted spec paths (simcore.parameters.CALIBRATION_PARAMETERS) to logged
drives or measured cycle results (simcore.calibration.calibrate) and saves the fit as a new
architecture, ``derived_from`` the original, which is never written to. Submission checks
everything it can before a row is written (ValidationError naming the field: ``parameters``,
``bounds``, ``targets``), so a refused request leaves nothing behind.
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
from simcore.parameters import CALIBRATION_PARAMETERS, get_value, resolve
from simcore.procedures import PROCEDURES
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.formatting import test_label
from tradestudy.jobs import transport
from tradestudy.jobs.claims import Claim, error_text, finish, report_progress
from tradestudy.jobs.kinds import JobKind, register
from tradestudy.models import Architecture, CalibrationJob, DriveLog
from tradestudy.validation.services import check_log_fits, user_or_none

MAX_NFEV_LIMIT = 500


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
        # a metric the test does not report would fail the job once it runs
        procedure = PROCEDURES.get(target["test"])
        if procedure is not None and procedure.figure(target["metric"]) is None:
            raise ValidationError(
                {
                    "targets": f"{where}: {test_label(target['test'])} does not report "
                    f"{target['metric']!r}"
                }
            )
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
        simcore_version=simcore.__version__,
        created_by=user_or_none(user),
    )
    job.full_clean(exclude=["architecture", "created_by", "calibrated_architecture"])
    job.save()
    transaction.on_commit(lambda: transport.dispatch([job.id], "calibration"))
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


def execute_calibration(claim: Claim) -> bool:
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
            on_progress=lambda percent: report_progress(claim, percent, CalibrationJob),
        )
    except Exception as exc:
        return finish(CalibrationJob, claim, error=error_text(exc))

    def save_version() -> dict:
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


register(JobKind("calibration", CalibrationJob, lambda claim: execute_calibration(claim)))
