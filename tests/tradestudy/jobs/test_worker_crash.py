"""A worker killed with SIGKILL in the middle of a run: the run is delivered again and
completes once, or is marked failed; it is never left running and never has two results.

The workers sleep EVSTUDY_TEST_RUN_DELAY_S after each claim (test-only setting) so there is
time to kill them mid-run; short time limits make a lost message come back within seconds.
"""

import os
import signal

import pytest
import redis

from tests.tradestudy.jobs.celery_workers import wait_until
from tradestudy.jobs import runs as run_jobs
from tradestudy.jobs import transport
from tradestudy.models import Run, RunSeries

pytestmark = pytest.mark.django_db(transaction=True)

SLOW = {
    "EVSTUDY_TEST_RUN_DELAY_S": "3",
    "SIMULATION_TIME_LIMIT_S": "8",
    "CELERY_VISIBILITY_TIMEOUT_S": "10",
}


def running_attempt(run_id, attempt):
    row = Run.objects.filter(id=run_id).values("status", "attempts", "worker").get()
    return row if row["status"] == "running" and row["attempts"] == attempt else None


def broker_is_empty(url):
    client = redis.Redis.from_url(url)
    return client.llen("simulations") == 0 and client.hlen("unacked") == 0


def test_it_runs_again_once_when_the_pool_process_is_killed(architecture, start_worker):
    worker = start_worker("crash-child", concurrency=1, **SLOW)
    run = run_jobs.submit_run(architecture, "udds")
    first = wait_until(lambda: running_attempt(run.id, 1), 20, what="the first attempt")
    os.kill(int(first["worker"].rsplit(":", 1)[1]), signal.SIGKILL)

    assert transport.wait_for([run.id], timeout_s=30), worker.log()
    run.refresh_from_db()
    assert (run.status, run.attempts, run.error) == ("succeeded", 2, ""), worker.log()
    assert run.worker != first["worker"]
    assert RunSeries.objects.filter(run=run).count() == 1
    assert "WorkerLostError" in worker.log()


def test_it_runs_again_once_when_the_whole_worker_is_killed(
    architecture, start_worker, celery_broker
):
    doomed = start_worker("crash-all", concurrency=1, **SLOW)
    run = run_jobs.submit_run(architecture, "udds")
    wait_until(lambda: running_attempt(run.id, 1), 20, what="the first attempt")
    doomed.kill()
    assert Run.objects.get(id=run.id).status == "running"

    rescuer = start_worker("rescuer", concurrency=1, **SLOW)
    assert transport.wait_for([run.id], timeout_s=40), rescuer.log()
    # The killed worker's message comes back after the visibility timeout; it must find the
    # run done and change nothing.
    wait_until(lambda: broker_is_empty(celery_broker), 40, what="the lost message to drain")
    run.refresh_from_db()
    assert (run.status, run.attempts) == ("succeeded", 2), rescuer.log()
    assert RunSeries.objects.filter(run=run).count() == 1


def test_it_marks_the_run_failed_when_it_is_out_of_attempts(architecture, start_worker):
    worker = start_worker("crash-once", concurrency=1, SIMULATION_MAX_ATTEMPTS="1", **SLOW)
    run = run_jobs.submit_run(architecture, "udds")
    first = wait_until(lambda: running_attempt(run.id, 1), 20, what="the first attempt")
    os.kill(int(first["worker"].rsplit(":", 1)[1]), signal.SIGKILL)

    assert transport.wait_for([run.id], timeout_s=30), worker.log()
    run.refresh_from_db()
    assert run.status == "failed"
    assert run.error.startswith("the worker running this run was lost 1 times")
    assert run.results is None and not RunSeries.objects.filter(run=run).exists()
