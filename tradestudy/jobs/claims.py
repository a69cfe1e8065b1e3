"""The claim protocol every job kind shares (:mod:`tradestudy.jobs`): claim a job, report its
progress, and recover the jobs whose attempt was lost."""

from __future__ import annotations

import os
import socket
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from datetime import timedelta
from typing import Any

from celery.exceptions import SoftTimeLimitExceeded
from django.conf import settings
from django.db import close_old_connections, connection, transaction
from django.db.models import F
from django.utils import timezone

from simcore.errors import SimcoreInputError
from tradestudy.choices import RunStatus
from tradestudy.jobs.kinds import KINDS, JobKind, kind_of
from tradestudy.models import Run

FINISHED = (RunStatus.SUCCEEDED, RunStatus.FAILED)


def worker_id() -> str:
    """host:pid of this process (read at call time: prefork children get their own pid)."""
    return f"{socket.gethostname()}:{os.getpid()}"


def claim_grace() -> timedelta:
    # Covers clock differences between hosts and the time between a kill and the claim check.
    return timedelta(seconds=max(5, settings.SIMULATION_TIME_LIMIT_S // 10))


@dataclass(frozen=True)
class Claim:
    """The right to run one attempt of a run."""

    run_id: Any
    token: uuid.UUID
    attempt: int


@dataclass(frozen=True)
class ClaimOutcome:
    """What a delivery of a run id should do: run ``claim``, retry later, or nothing."""

    claim: Claim | None = None
    retry_after_s: float | None = None
    reason: str = ""


def _process_alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stat:
            # A zombie (killed, not yet reaped) is gone for our purpose.
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False
    except OSError:
        pass
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def worker_gone(worker: str) -> bool:
    """Whether the process that holds a claim is known to be dead (only knowable on its host)."""
    host, _, pid = worker.rpartition(":")
    if host != socket.gethostname() or not pid.isdigit():
        return False
    return not _process_alive(int(pid))


def _claim_is_stale(row: dict, now) -> bool:
    limit = timedelta(seconds=settings.SIMULATION_TIME_LIMIT_S) + claim_grace()
    return (
        row["claimed_at"] is None or row["claimed_at"] < now - limit or worker_gone(row["worker"])
    )


def _lost_message(row: dict) -> str:
    return (
        f"the worker running this run was lost {row['attempts']} times "
        f"(last: {row['worker'] or 'unknown'}); not retried"
    )


def claim_run(run_id: Any, model: type = Run) -> ClaimOutcome:
    """Claim a queued job (a run by default), or take over a stale claim (see the module
    docstring)."""
    token, now, me = uuid.uuid4(), timezone.now(), worker_id()
    claimed = model.objects.filter(id=run_id, status=RunStatus.QUEUED).update(
        status=RunStatus.RUNNING,
        attempts=F("attempts") + 1,
        claim_token=token,
        claimed_at=now,
        started_at=now,
        worker=me,
        progress=0,
        error="",
    )
    if claimed:
        return ClaimOutcome(Claim(run_id, token, _attempts(run_id, model)))
    row = (
        model.objects.filter(id=run_id)
        .values(
            "status",
            "claim_token",
            "claimed_at",
            "worker",
            "attempts",
            *kind_of(model).parent_fields,
        )
        .first()
    )
    if row is None:
        return ClaimOutcome(reason="no such run")
    if row["status"] != RunStatus.RUNNING:
        return ClaimOutcome(reason=f"already {row['status']}")
    if not _claim_is_stale(row, now):
        due = row["claimed_at"] + timedelta(seconds=settings.SIMULATION_TIME_LIMIT_S)
        wait = (due + claim_grace() - now).total_seconds()
        return ClaimOutcome(retry_after_s=max(1.0, wait), reason="claimed by a live attempt")
    held = model.objects.filter(id=run_id, status=RunStatus.RUNNING, claim_token=row["claim_token"])
    if row["attempts"] >= settings.SIMULATION_MAX_ATTEMPTS:
        if held.update(status=RunStatus.FAILED, error=_lost_message(row), finished_at=now):
            kind_of(model).on_finished(row)
        return ClaimOutcome(reason="too many lost attempts")
    taken = held.update(
        attempts=F("attempts") + 1,
        claim_token=token,
        claimed_at=now,
        started_at=now,
        worker=me,
        progress=0,
    )
    if not taken:  # another delivery took it over first
        return ClaimOutcome(reason="taken over by another attempt")
    return ClaimOutcome(Claim(run_id, token, _attempts(run_id, model)))


def _attempts(run_id: Any, model: type = Run) -> int:
    return model.objects.filter(id=run_id).values_list("attempts", flat=True).first() or 0


def reconnect_if_dropped() -> None:
    """Check the database connection before a write that follows a simulation, and reconnect
    if it was dropped meanwhile (a server restart, a failover, an idle timeout): what Django
    does at the start of a request (CONN_HEALTH_CHECKS). Not inside a transaction, whose
    connection must be kept."""
    if not connection.in_atomic_block:
        close_old_connections()


def report_progress(claim: Claim, percent: int, model: type = Run) -> None:
    reconnect_if_dropped()
    model.objects.filter(id=claim.run_id, claim_token=claim.token).update(progress=percent)


def process(run_id: Any, kind: str = "run") -> ClaimOutcome:
    """One delivery of a job id (what a task and the in-process runner do)."""
    job_kind = KINDS[kind]
    outcome = claim_run(run_id, job_kind.model)
    if outcome.claim is not None:
        job_kind.execute(outcome.claim)
    return outcome


def recover(send: Callable[..., None], *, requeue_queued: bool = False) -> dict[str, list]:
    """Re-dispatch (with ``send(ids, kind)``) the jobs of every kind whose attempt was lost,
    and fail those out of attempts.

    A RUNNING job whose claim is stale (see claim_run) goes back to QUEUED, or to FAILED after
    SIMULATION_MAX_ATTEMPTS; with ``requeue_queued`` (the in-process runner, whose queue dies
    with its process) QUEUED jobs are dispatched again too. Dispatching a job twice is
    harmless: only one delivery can claim it.
    """
    found: dict[str, list] = {"requeued": [], "failed": [], "dispatched": []}
    for kind in KINDS.values():
        for key, ids in _recover(kind, requeue_queued, send).items():
            found[key].extend(ids)
    return found


def _recover(kind: JobKind, requeue_queued: bool, send: Callable[..., None]) -> dict[str, list]:
    model = kind.model
    now = timezone.now()
    requeued, failed = [], []
    rows = model.objects.filter(status=RunStatus.RUNNING).values(
        "id", "claim_token", "claimed_at", "worker", "attempts", *kind.parent_fields
    )
    for row in rows:
        if not _claim_is_stale(row, now):
            continue
        held = model.objects.filter(
            id=row["id"], status=RunStatus.RUNNING, claim_token=row["claim_token"]
        )
        if row["attempts"] >= settings.SIMULATION_MAX_ATTEMPTS:
            if held.update(status=RunStatus.FAILED, error=_lost_message(row), finished_at=now):
                failed.append(row["id"])
                kind.on_finished(row)
        elif held.update(status=RunStatus.QUEUED, claim_token=None, worker="", progress=0):
            requeued.append(row["id"])
    queued = requeued
    if requeue_queued:
        queued = list(
            model.objects.filter(status=RunStatus.QUEUED)
            .order_by("created_at")
            .values_list("id", flat=True)
        )
    if queued:
        # a run keeps the one-argument call (its kind is the default)
        send(*((queued,) if kind.name == "run" else (queued, kind.name)))
    return {"requeued": requeued, "failed": failed, "dispatched": queued}


def error_text(exc: Exception) -> str:
    """What a failed job stores as its error: simcore's message for bad input, the time limit,
    or the exception (a bug must fail the job, not the worker)."""
    if isinstance(exc, SimcoreInputError):
        return str(exc)
    if isinstance(exc, SoftTimeLimitExceeded):
        return f"time limit of {settings.SIMULATION_TIME_LIMIT_S} s exceeded"
    return f"{exc.__class__.__name__}: {exc}"


def finish(
    model: type,
    claim: Claim,
    *,
    error: str = "",
    results: dict | None = None,
    on_success: Callable[[], dict] | None = None,
    **fields: Any,
) -> bool:
    """Store the outcome of the attempt holding ``claim``, all or nothing; False if the claim
    was lost meanwhile.

    ``on_success()`` runs inside the transaction, after the claim is confirmed, and returns
    more fields to store (a calibration's new architecture; a run stores its series), so a
    lost claim creates nothing. The kind's ``on_finished`` follows the commit.
    """
    kind = kind_of(model)
    reconnect_if_dropped()
    now = timezone.now()
    with transaction.atomic():
        row = (
            model.objects.select_for_update()
            .filter(id=claim.run_id, claim_token=claim.token, status=RunStatus.RUNNING)
            .values("started_at", *kind.parent_fields)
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
    kind.on_finished(row)
    return True
