"""Celery tasks: thin wrappers that take a job id and call tradestudy.jobs.claims.

They go to the ``simulations`` queue (CELERY_TASK_ROUTES). Acknowledged late and rejected when
the worker process is lost, so a killed worker's run is delivered again; claims.claim_run decides
whether that delivery runs it, waits, or finds it already done.
"""

from __future__ import annotations

from celery import shared_task
from celery.signals import worker_ready

from tradestudy.jobs import claims, transport

RETRY_CAP_S = 60.0


@shared_task(
    bind=True,
    name="tradestudy.tasks.run_simulation",
    acks_late=True,
    reject_on_worker_lost=True,
    max_retries=None,
)
def run_simulation(self, run_id: str) -> None:
    """Claim the run, simulate it, store results or the error (all in tradestudy.jobs)."""
    outcome = claims.process(run_id)
    if outcome.retry_after_s is not None:
        # The run is held by an attempt that may still be alive: look again when its claim
        # would be stale (at most a minute ahead, so the delayed message is never held past
        # the broker's visibility timeout). Ends: a claim is stale by the time limit.
        raise self.retry(countdown=min(outcome.retry_after_s, RETRY_CAP_S))


@shared_task(
    bind=True,
    name="tradestudy.tasks.run_job",
    acks_late=True,
    reject_on_worker_lost=True,
    max_retries=None,
)
def run_job(self, kind: str, job_id: str) -> None:
    """A validation or calibration job (tradestudy.jobs.kinds): the same claim, execute and retry as
    run_simulation."""
    outcome = claims.process(job_id, kind)
    if outcome.retry_after_s is not None:
        raise self.retry(countdown=min(outcome.retry_after_s, RETRY_CAP_S))


@shared_task(name="tradestudy.tasks.recover_runs")
def recover_runs() -> dict:
    """Re-dispatch runs whose attempt was lost (for celery beat or a cron)."""
    found = transport.recover_runs()
    return {key: [str(run_id) for run_id in ids] for key, ids in found.items()}


@worker_ready.connect
def _recover_on_start(sender=None, **kwargs) -> None:
    # A worker starting after a crash finds the runs its predecessor left RUNNING.
    transport.recover_runs()
