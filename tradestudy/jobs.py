"""Simulation jobs: submit runs and studies, claim a run, simulate it, store it, recover it.

The database is the source of truth; the broker (Celery on Redis) or the in-process runner only
carries run ids. Rows are created first and dispatched with ``transaction.on_commit``, so a
worker never looks for a row that is not committed yet.

Claim protocol (every step a conditional UPDATE, so two processes never both win):

- A QUEUED run is claimed by ``filter(id=..., status=QUEUED).update(status=RUNNING, ...)``; the
  claim draws a new ``claim_token``, adds one to ``attempts`` and records ``claimed_at`` and the
  claiming process (``worker`` = host:pid).
- Only the holder of the current token may report progress or store the outcome: the final
  write locks the row filtered on the token and stores results, series and status in one
  transaction. An attempt whose claim was taken over writes nothing, so results are never
  duplicated.
- A message delivered again (worker killed: Celery requeues it, or Redis restores it after the
  visibility timeout) finds the run RUNNING. It takes the claim over only when the previous
  attempt cannot still be running: its process is gone (same host, pid no longer alive), or
  the claim is older than the hard time limit plus a grace (Celery would have killed it by
  then). Otherwise it asks to be retried once that moment has passed.
- After SIMULATION_MAX_ATTEMPTS claims a lost run is marked failed instead of taken over, so a
  run that kills its worker every time ends instead of looping.
- ``recover_runs`` applies the same rule to every RUNNING row (and, for the in-process runner,
  re-dispatches QUEUED rows left by a stopped process): ``manage.py recover_runs`` and the
  in-process runner's start call it.

A study's status and progress follow from its runs (refresh_study, after each run finishes),
and so do a sweep's (tradestudy.sweeps.refresh_sweep).

The same protocol carries the other job kinds (job_kinds): a validation run and a
calibration (tradestudy.analysis) are claimed, taken over and recovered by the same functions,
given their model; only what a claim executes differs.
"""

from __future__ import annotations

import math
import os
import socket
import time
import uuid
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from datetime import timedelta
from typing import Any

import numpy as np
from django.conf import settings
from django.db import close_old_connections, connection, transaction
from django.db.models import Count, F, Max, Min, Q
from django.utils import timezone

import simcore
from simcore import procedures
from simcore.cycles import Cycle
from simcore.spec import parse_spec
from tradestudy.choices import RunStatus
from tradestudy.models import (
    Architecture,
    CalibrationJob,
    DriveCycle,
    Run,
    RunSeries,
    Study,
    ValidationRun,
)

FINISHED = (RunStatus.SUCCEEDED, RunStatus.FAILED)


def simcore_version() -> str:
    return getattr(simcore, "__version__", "")


def worker_id() -> str:
    """host:pid of this process (read at call time: prefork children get their own pid)."""
    return f"{socket.gethostname()}:{os.getpid()}"


def claim_grace() -> timedelta:
    # Covers clock differences between hosts and the time between a kill and the claim check.
    return timedelta(seconds=max(5, settings.SIMULATION_TIME_LIMIT_S // 10))


# ---------------------------------------------------------------------------------------------
# Submission


def queue_run(
    architecture: Architecture,
    test: str,
    strategy: str = "",
    regen: bool | None = None,
    study: Study | None = None,
    user: Any = None,
    cycle: DriveCycle | None = None,
) -> Run:
    """A queued run with the architecture's spec (and, for test ``cycle``, the cycle's trace)
    frozen as they are now (not dispatched)."""
    run = Run(
        study=study,
        architecture=architecture,
        test=test,
        cycle=cycle,
        cycle_trace=cycle_trace(cycle) if cycle is not None else None,
        strategy=strategy,
        regen=regen,
        spec=architecture.to_spec(),
        simcore_version=simcore_version(),
        created_by=user if getattr(user, "is_authenticated", False) else None,
    )
    # The related rows are in hand; validating them again would only re-read them.
    run.full_clean(exclude=["architecture", "study", "created_by", "cycle"])
    run.save()
    return run


def cycle_trace(cycle: DriveCycle) -> dict[str, Any]:
    """What a run keeps of its cycle: the name and the series as they are now."""
    return {
        "name": cycle.name,
        "time_s": list(cycle.time_s),
        "speed_mps": list(cycle.speed_mps),
        "grade": list(cycle.grade) if cycle.grade else None,
    }


def simcore_cycle(trace: dict[str, Any]) -> Cycle:
    time_s = np.asarray(trace["time_s"], dtype=float)
    grade = trace.get("grade")
    return Cycle(
        name=trace["name"],
        time_s=time_s,
        speed_mps=np.asarray(trace["speed_mps"], dtype=float),
        grade=np.asarray(grade, dtype=float) if grade else np.zeros_like(time_s),
    )


def submit_run(
    architecture: Architecture,
    test: str,
    strategy: str = "",
    regen: bool | None = None,
    *,
    user: Any = None,
    cycle: DriveCycle | None = None,
) -> Run:
    """Create a queued run and dispatch it once the surrounding transaction commits."""
    run = queue_run(architecture, test, strategy, regen, user=user, cycle=cycle)
    transaction.on_commit(lambda: dispatch([run.id]))
    return run


def submit_study(
    study: Study,
    *,
    user: Any = None,
    combinations: Iterable[tuple[Architecture, str, str, bool | None]] | None = None,
) -> list[Run]:
    """Create one queued run per combination of ``study`` and dispatch them as one group.

    ``combinations`` (architecture, test, strategy, regen) replaces the study's full product,
    e.g. to run only the figures a comparison page is missing.
    """
    from tradestudy.services import study_combinations

    if combinations is None:
        combinations = study_combinations(study)
    runs = [
        queue_run(architecture, test, strategy, regen, study=study, user=user)
        for architecture, test, strategy, regen in combinations
    ]
    Study.objects.filter(pk=study.pk).update(
        status=RunStatus.SUCCEEDED if not runs else RunStatus.QUEUED,
        progress=0 if runs else 100,
        simcore_version=simcore_version(),
    )
    ids = [run.id for run in runs]
    if ids:
        transaction.on_commit(lambda: dispatch(ids))
    return runs


def dispatch(run_ids: Sequence[Any], kind: str = "run") -> None:
    """Hand job ids of one kind (job_kinds) to the Celery workers (with REDIS_URL) or to the
    in-process runner."""
    if not run_ids:
        return
    if settings.REDIS_URL:
        from celery import group

        from tradestudy.tasks import run_job, run_simulation

        if kind == "run":
            signatures = [run_simulation.s(str(run_id)) for run_id in run_ids]
        else:
            signatures = [run_job.s(kind, str(job_id)) for job_id in run_ids]
        if len(signatures) == 1:
            signatures[0].delay()
        else:
            group(signatures).apply_async()
    else:
        from tradestudy.runner import runner

        runner.submit(run_ids, kind)


def job_kinds() -> dict[str, tuple[type, Callable[[Claim], bool]]]:
    """Job kind -> (its model, what executes a claim of it)."""
    from tradestudy import analysis

    return {
        "run": (Run, execute_claim),
        "validation": (ValidationRun, analysis.execute_validation),
        "calibration": (CalibrationJob, analysis.execute_calibration),
    }


def _parent_fields(model: type) -> tuple[str, ...]:
    # The rows whose status follows a run's: its study and its sweep.
    return ("study_id", "sweep_id") if model is Run else ()


def refresh_parents(row: dict) -> None:
    """Refresh the study and the sweep a finished run belongs to (if any)."""
    refresh_study(row.get("study_id"))
    if row.get("sweep_id") is not None:
        from tradestudy.sweeps import refresh_sweep

        refresh_sweep(row["sweep_id"])


# ---------------------------------------------------------------------------------------------
# Claim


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
        .values("status", "claim_token", "claimed_at", "worker", "attempts", *_parent_fields(model))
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
            refresh_parents(row)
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


# ---------------------------------------------------------------------------------------------
# Simulation


def json_safe(value: Any) -> Any:
    """JSON has no NaN or infinity: non-finite figures are null, as on the command line."""
    if isinstance(value, dict):
        return {key: json_safe(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(item) for item in value]
    if isinstance(value, (bool, str)) or value is None:
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def _series_of(result: Any) -> dict[str, Any]:
    arrays = {"time_s": result.time_s, "reference_mps": result.reference_mps}
    arrays.update(result.series)
    return arrays


def simulate(
    spec_document: dict,
    test: str,
    strategy: str | None,
    regen: bool | None,
    on_progress: Callable[[int], None] = lambda percent: None,
    cycle: dict[str, Any] | None = None,
) -> tuple[dict, dict[str, dict[str, Any]]]:
    """Figures (the command line's JSON object) and the time series of each part.

    ``all`` and ``range`` are run part by part, so progress can be reported between parts
    and each part's series kept; their figures are assembled as simcore.run_test does.
    ``cycle``: the trace of test ``cycle`` (cycle_trace's form).
    """
    spec = parse_spec(spec_document)
    parts = procedures.parts_of(test)
    figures: dict[str, dict] = {}
    series: dict[str, dict[str, Any]] = {}
    for done, part in enumerate(parts, start=1):
        out = simcore.run_test(
            spec,
            part,
            strategy=strategy,
            regen=regen,
            cycle=simcore_cycle(cycle) if cycle is not None else None,
            keep_result=True,
        )
        result = out.pop("result", None)
        if result is not None:
            series[part] = _series_of(result)
        figures[part] = out
        if done < len(parts):
            on_progress(min(99, 100 * done // len(parts)))
    if len(parts) == 1:
        return json_safe(figures[test]), series
    strategy, regen = figures[parts[0]]["strategy"], figures[parts[0]]["regen"]
    if test != procedures.ALL:  # a composite (range): its parts' figures, combined
        return json_safe(procedures.combined_of(test, figures, strategy, regen)), series
    for comp in procedures.procedures(procedures.COMPOSITE):
        figures[comp.name] = procedures.combined_of(comp.name, figures, strategy, regen)
    return json_safe(figures), series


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


def execute_claim(claim: Claim) -> bool:
    """Simulate a claimed run and store the outcome; False if the claim was lost meanwhile."""
    from celery.exceptions import SoftTimeLimitExceeded

    run = Run.objects.get(id=claim.run_id)
    if settings.EVSTUDY_TEST_RUN_DELAY_S:
        time.sleep(settings.EVSTUDY_TEST_RUN_DELAY_S)
    try:
        results, series = simulate(
            run.spec,
            run.test,
            run.strategy or None,
            run.regen,
            on_progress=lambda percent: report_progress(claim, percent),
            cycle=run.cycle_trace,
        )
    except simcore.SimcoreInputError as exc:
        return finish(claim, error=str(exc))
    except SoftTimeLimitExceeded:
        return finish(claim, error=f"time limit of {settings.SIMULATION_TIME_LIMIT_S} s exceeded")
    except Exception as exc:  # a simulation bug must fail this run, not the worker or study
        return finish(claim, error=f"{exc.__class__.__name__}: {exc}")
    return finish(claim, results=results, series=series)


def finish(
    claim: Claim,
    *,
    results: dict | None = None,
    series: dict[str, dict[str, Any]] | None = None,
    error: str = "",
) -> bool:
    """Store the outcome of the attempt holding ``claim``, all or nothing."""
    reconnect_if_dropped()
    now = timezone.now()
    with transaction.atomic():
        row = (
            Run.objects.select_for_update()
            .filter(id=claim.run_id, claim_token=claim.token, status=RunStatus.RUNNING)
            .values("started_at", "study_id", "sweep_id")
            .first()
        )
        if row is None:
            return False
        if error:
            status, results = RunStatus.FAILED, None
        else:
            status = RunStatus.SUCCEEDED
            RunSeries.objects.bulk_create(
                RunSeries(
                    run_id=claim.run_id,
                    part=part,
                    samples=len(arrays["time_s"]),
                    names=list(arrays),
                    data=RunSeries.pack(arrays),
                )
                for part, arrays in (series or {}).items()
            )
        started = row["started_at"] or now
        Run.objects.filter(id=claim.run_id).update(
            status=status,
            results=results,
            error=error,
            progress=100,
            finished_at=now,
            wall_time_s=(now - started).total_seconds(),
        )
    refresh_parents(row)
    return True


def execute_run(run_id: Any) -> Run:
    """Claim and simulate a run in this process; the row as it is afterwards.

    A run that is not queued (finished, or held by a live attempt) is returned untouched.
    """
    outcome = claim_run(run_id)
    if outcome.claim is not None:
        execute_claim(outcome.claim)
    return Run.objects.get(id=run_id)


def process(run_id: Any, kind: str = "run") -> ClaimOutcome:
    """One delivery of a job id (what a task and the in-process runner do)."""
    model, execute = job_kinds()[kind]
    outcome = claim_run(run_id, model)
    if outcome.claim is not None:
        execute(outcome.claim)
    return outcome


# ---------------------------------------------------------------------------------------------
# Studies and recovery


def study_status(counts: dict[str, int]) -> str:
    """A study's status from the number of its runs in each status."""
    total = sum(counts.values())
    finished = counts.get(RunStatus.SUCCEEDED, 0) + counts.get(RunStatus.FAILED, 0)
    if total and finished == total:
        return RunStatus.FAILED if counts.get(RunStatus.FAILED) else RunStatus.SUCCEEDED
    if counts.get(RunStatus.RUNNING) or finished:
        return RunStatus.RUNNING
    return RunStatus.QUEUED if total else RunStatus.SUCCEEDED


def refresh_study(study_id: int | None) -> None:
    """Recompute a study's status, progress (share of runs finished) and timing.

    The study row is locked while its runs are counted, so of two runs finishing together the
    second to refresh sees both (no lost update of the progress).
    """
    if study_id is None:
        return
    with transaction.atomic():
        if not Study.objects.select_for_update().filter(pk=study_id).exists():
            return
        runs = Run.objects.filter(study_id=study_id)
        counts = {row["status"]: row["n"] for row in runs.values("status").annotate(n=Count("id"))}
        times = runs.aggregate(
            started=Min("started_at"),
            finished=Max("finished_at"),
            open=Count("id", filter=~Q(status__in=FINISHED)),
        )
        total = sum(counts.values())
        finished = counts.get(RunStatus.SUCCEEDED, 0) + counts.get(RunStatus.FAILED, 0)
        Study.objects.filter(pk=study_id).update(
            status=study_status(counts),
            progress=100 * finished // total if total else 100,
            started_at=times["started"],
            finished_at=times["finished"] if not times["open"] else None,
        )


def recover_runs(*, requeue_queued: bool = False) -> dict[str, list]:
    """Re-dispatch jobs (runs, validations, calibrations) whose attempt was lost, fail those out
    of attempts.

    A RUNNING job whose claim is stale (see claim_run) goes back to QUEUED, or to FAILED after
    SIMULATION_MAX_ATTEMPTS; with ``requeue_queued`` (the in-process runner, whose queue dies
    with its process) QUEUED jobs are dispatched again too. Dispatching a job twice is
    harmless: only one delivery can claim it.
    """
    found: dict[str, list] = {"requeued": [], "failed": [], "dispatched": []}
    for kind, (model, _) in job_kinds().items():
        for key, ids in _recover(kind, model, requeue_queued).items():
            found[key].extend(ids)
    return found


def _recover(kind: str, model: type, requeue_queued: bool) -> dict[str, list]:
    now = timezone.now()
    requeued, failed = [], []
    rows = model.objects.filter(status=RunStatus.RUNNING).values(
        "id", "claim_token", "claimed_at", "worker", "attempts", *_parent_fields(model)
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
                refresh_parents(row)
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
        dispatch(*((queued,) if kind == "run" else (queued, kind)))
    return {"requeued": requeued, "failed": failed, "dispatched": queued}


def wait_for(run_ids: Iterable[Any], timeout_s: float, poll_s: float = 0.05) -> bool:
    """Poll until every run is finished (for scripts and tests); False on timeout."""
    ids = list(run_ids)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if not Run.objects.filter(id__in=ids).exclude(status__in=FINISHED).exists():
            return True
        time.sleep(poll_s)
    return False
