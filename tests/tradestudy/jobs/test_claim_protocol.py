"""The claim: one winner per queued run, take-over of a lost attempt, never a second writer."""

import socket
import uuid
from datetime import timedelta

import pytest
from django.utils import timezone

from tests.tradestudy.jobs.conftest import DEAD_PID
from tradestudy.jobs import claims
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import Run, RunSeries

pytestmark = pytest.mark.django_db


def make_running(run, *, worker, attempts=1, age_s=0.0):
    token = uuid.uuid4()
    claimed = timezone.now() - timedelta(seconds=age_s)
    Run.objects.filter(id=run.id).update(
        status="running",
        claim_token=token,
        claimed_at=claimed,
        started_at=claimed,
        worker=worker,
        attempts=attempts,
    )
    return token


def test_it_lets_one_delivery_claim_a_queued_run(architecture):
    run = run_jobs.queue_run(architecture, "udds")
    first = claims.claim_run(run.id)
    second = claims.claim_run(run.id)
    assert first.claim is not None and first.claim.attempt == 1
    assert second.claim is None
    run.refresh_from_db()
    assert (run.status, run.attempts, run.worker) == ("running", 1, claims.worker_id())
    assert run.claim_token == first.claim.token


def test_it_asks_to_retry_later_while_the_holder_may_be_alive(architecture, settings):
    settings.SIMULATION_TIME_LIMIT_S = 60
    run = run_jobs.queue_run(architecture, "udds")
    make_running(run, worker=claims.worker_id(), age_s=10)
    outcome = claims.claim_run(run.id)
    assert outcome.claim is None
    # stale at claimed_at + 60 s limit + 6 s grace
    assert 55 <= outcome.retry_after_s <= 57


def test_it_takes_over_a_run_whose_worker_is_gone(architecture):
    run = run_jobs.queue_run(architecture, "braking")
    old = make_running(run, worker=f"{socket.gethostname()}:{DEAD_PID}")
    outcome = claims.claim_run(run.id)
    assert outcome.claim is not None and outcome.claim.token != old
    assert outcome.claim.attempt == 2
    run_jobs.execute_claim(outcome.claim)
    run.refresh_from_db()
    assert (run.status, run.attempts, run.progress) == ("succeeded", 2, 100)


def test_it_takes_over_a_claim_older_than_the_time_limit(architecture, settings):
    settings.SIMULATION_TIME_LIMIT_S = 60
    run = run_jobs.queue_run(architecture, "braking")
    # another host: only the age tells that the attempt is over
    make_running(run, worker="elsewhere:123", age_s=60 + 6 + 1)
    assert claims.claim_run(run.id).claim is not None


def test_it_fails_a_run_that_lost_its_worker_too_often(architecture, settings):
    settings.SIMULATION_MAX_ATTEMPTS = 3
    run = run_jobs.queue_run(architecture, "udds")
    make_running(run, worker=f"{socket.gethostname()}:{DEAD_PID}", attempts=3)
    assert claims.claim_run(run.id).claim is None
    run.refresh_from_db()
    assert run.status == "failed"
    assert run.error.startswith("the worker running this run was lost 3 times")
    assert run.finished_at is not None


def test_it_discards_the_outcome_of_an_attempt_that_lost_its_claim(architecture):
    run = run_jobs.queue_run(architecture, "braking")
    stale = claims.claim_run(run.id).claim
    Run.objects.filter(id=run.id).update(worker=f"{socket.gethostname()}:{DEAD_PID}")
    current = claims.claim_run(run.id).claim
    assert run_jobs.execute_claim(stale) is False
    run.refresh_from_db()
    assert run.status == "running" and run.results is None
    assert not RunSeries.objects.filter(run=run).exists()
    assert run_jobs.execute_claim(current) is True
    run.refresh_from_db()
    assert run.status == "succeeded"
    assert RunSeries.objects.filter(run=run).count() == 1


def test_it_leaves_a_finished_run_alone(architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "braking").id)
    outcome = claims.claim_run(run.id)
    assert (outcome.claim, outcome.reason) == (None, "already succeeded")
    assert Run.objects.get(id=run.id).attempts == 1
