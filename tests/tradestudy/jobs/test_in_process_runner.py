"""Without REDIS_URL a daemon thread of this process runs the submitted jobs."""

import socket
import threading
import uuid

import pytest
from django.db import transaction
from django.utils import timezone

from tests.tradestudy.jobs.conftest import DEAD_PID
from tradestudy.jobs import claims, transport
from tradestudy.jobs import runs as run_jobs
from tradestudy.jobs.runner import InProcessRunner
from tradestudy.models import Run, Study
from tradestudy.studies import services as study_services

# The runner's thread has its own connection: it only sees committed rows.
pytestmark = pytest.mark.django_db(transaction=True)


@pytest.fixture
def runner(monkeypatch, settings):
    settings.REDIS_URL = None
    fresh = InProcessRunner()
    monkeypatch.setattr("tradestudy.jobs.runner.runner", fresh)
    yield fresh
    assert fresh.join(timeout_s=30)


def test_it_runs_a_submitted_run_in_a_thread_after_commit(architecture, runner):
    with transaction.atomic():
        run = run_jobs.submit_run(architecture, "braking")
        assert runner._thread is None  # nothing dispatched before the commit
    assert runner.join(timeout_s=30)
    run.refresh_from_db()
    assert run.status == "succeeded", run.error
    assert run.worker == claims.worker_id()
    assert runner._thread is not threading.current_thread()


def test_it_runs_a_study_to_the_end(architecture, runner):
    study = Study.objects.create(name="s", tests=["ivm60", "braking"], regen_options=[True, False])
    study.architectures.set([architecture])
    runs = study_services.submit_study(study)
    assert runner.join(timeout_s=60)
    study.refresh_from_db()
    assert (study.status, study.progress) == ("succeeded", 100)
    assert {run.status for run in Run.objects.filter(study=study)} == {"succeeded"}
    assert len(runs) == 4


def test_it_picks_up_what_a_stopped_process_left_behind(architecture, runner):
    left_queued = run_jobs.queue_run(architecture, "braking")
    left_running = run_jobs.queue_run(architecture, "ivm60")
    Run.objects.filter(id=left_running.id).update(
        status="running",
        claim_token=uuid.uuid4(),
        claimed_at=timezone.now(),
        worker=f"{socket.gethostname()}:{DEAD_PID}",
        attempts=1,
    )
    runner.submit([])
    assert runner.join(timeout_s=30)
    assert transport.wait_for([left_queued.id, left_running.id], timeout_s=30)
    assert Run.objects.get(id=left_queued.id).status == "succeeded"
    assert Run.objects.get(id=left_running.id).attempts == 2
