"""PostgreSQL drops the worker's connections in the middle of a run (pg_terminate_backend, as
a server restart or a failover would): the worker reconnects, the run stores its outcome once
in the attempt that was running, and the next run needs nothing either."""

import pytest
from django.db import connection

from tests.faults.conftest import assert_every_run_done_once
from tests.tradestudy.jobs.celery_workers import wait_until
from tradestudy.jobs import runs as run_jobs
from tradestudy.jobs import transport
from tradestudy.models import Run

pytestmark = pytest.mark.django_db(transaction=True)


def drop_other_connections() -> int:
    with connection.cursor() as cursor:
        cursor.execute(
            "SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity "
            "WHERE datname = current_database() AND pid <> pg_backend_pid()"
        )
        return cursor.fetchone()[0]


def test_it_reconnects_and_stores_the_run_once(architecture, workers):
    worker = workers("w1", concurrency=1, EVSTUDY_TEST_RUN_DELAY_S="2")
    run = run_jobs.submit_run(architecture, "braking")
    wait_until(
        lambda: Run.objects.filter(id=run.id, status="running").exists(),
        20,
        what="the run to start",
    )
    assert drop_other_connections() >= 1

    assert transport.wait_for([run.id], timeout_s=30), worker.log()
    run.refresh_from_db()
    assert run.attempts == 1, worker.log()
    assert_every_run_done_once([run], worker.log())

    # The worker's idle connections were dropped too: the next run reconnects at its start.
    drop_other_connections()
    following = run_jobs.submit_run(architecture, "ivm60")
    assert transport.wait_for([following.id], timeout_s=30), worker.log()
    assert_every_run_done_once([following], worker.log())
