"""recover_runs: lost attempts go back to the queue or fail; live ones are left alone."""

import socket
import uuid

import pytest
from django.utils import timezone

from tests.tradestudy.jobs.conftest import DEAD_PID
from tradestudy.jobs import claims, transport
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import Run

pytestmark = pytest.mark.django_db


@pytest.fixture
def dispatched(monkeypatch):
    sent = []
    monkeypatch.setattr(transport, "dispatch", lambda ids: sent.extend(ids))
    return sent


def running(architecture, worker, attempts=1):
    run = run_jobs.queue_run(architecture, "udds")
    Run.objects.filter(id=run.id).update(
        status="running",
        claim_token=uuid.uuid4(),
        claimed_at=timezone.now(),
        worker=worker,
        attempts=attempts,
    )
    return run


def test_it_requeues_a_run_whose_worker_died(architecture, dispatched):
    run = running(architecture, f"{socket.gethostname()}:{DEAD_PID}")
    found = transport.recover_runs()
    assert found["requeued"] == [run.id]
    assert dispatched == [run.id]
    run.refresh_from_db()
    assert (run.status, run.claim_token, run.attempts) == ("queued", None, 1)


def test_it_leaves_a_live_attempt_running(architecture, dispatched):
    run = running(architecture, claims.worker_id())
    assert transport.recover_runs() == {"requeued": [], "failed": [], "dispatched": []}
    assert Run.objects.get(id=run.id).status == "running"


def test_it_fails_a_lost_run_out_of_attempts(architecture, dispatched, settings):
    settings.SIMULATION_MAX_ATTEMPTS = 2
    run = running(architecture, f"{socket.gethostname()}:{DEAD_PID}", attempts=2)
    assert transport.recover_runs()["failed"] == [run.id]
    assert Run.objects.get(id=run.id).status == "failed"
    assert dispatched == []


def test_it_dispatches_queued_runs_again_for_the_in_process_runner(architecture, dispatched):
    run = run_jobs.queue_run(architecture, "udds")
    assert transport.recover_runs()["dispatched"] == []
    assert transport.recover_runs(requeue_queued=True)["dispatched"] == [run.id]
