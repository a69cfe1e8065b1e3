"""Hand job ids to the Celery workers (with REDIS_URL) or to the in-process runner, and wait for
them (scripts and tests)."""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from typing import Any

from celery import group, signature
from django.conf import settings

from tradestudy.jobs import runner as in_process
from tradestudy.jobs.claims import FINISHED, recover
from tradestudy.models import Run

# The tasks of tradestudy.tasks, sent by name (that module imports this one's callers).
RUN_TASK = "tradestudy.tasks.run_simulation"
JOB_TASK = "tradestudy.tasks.run_job"


def dispatch(run_ids: Sequence[Any], kind: str = "run") -> None:
    """Hand job ids of one kind (tradestudy.jobs.kinds) to the Celery workers (with
    REDIS_URL) or to the in-process runner."""
    if not run_ids:
        return
    if settings.REDIS_URL:
        if kind == "run":
            signatures = [signature(RUN_TASK, args=(str(run_id),)) for run_id in run_ids]
        else:
            signatures = [signature(JOB_TASK, args=(kind, str(job_id))) for job_id in run_ids]
        if len(signatures) == 1:
            signatures[0].delay()
        else:
            group(signatures).apply_async()
    else:
        in_process.runner.submit(run_ids, kind)


def recover_runs(*, requeue_queued: bool = False) -> dict[str, list]:
    """:func:`tradestudy.jobs.claims.recover`, re-dispatching through :func:`dispatch`."""
    return recover(dispatch, requeue_queued=requeue_queued)


def wait_for(run_ids: Iterable[Any], timeout_s: float, poll_s: float = 0.05) -> bool:
    """Poll until every run is finished (for scripts and tests); False on timeout."""
    ids = list(run_ids)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if not Run.objects.filter(id__in=ids).exclude(status__in=FINISHED).exists():
            return True
        time.sleep(poll_s)
    return False
