"""The broker restarts while a study runs and loses every message it held: each run still
ends once, none stays queued or running.

The workers reconnect by themselves; on every (re)connection they re-dispatch the queued runs
(the database is the source of truth; a run dispatched twice is claimed once), and a run in
progress goes on through the outage and stores its outcome.
"""

import time

import pytest

from tests.faults.conftest import assert_every_run_done_once, make_study
from tests.tradestudy.jobs.celery_workers import wait_until
from tradestudy.jobs import transport
from tradestudy.models import Run, Study
from tradestudy.studies import services as study_services

pytestmark = pytest.mark.django_db(transaction=True)


def test_it_finishes_every_run_of_a_study_once_across_a_redis_restart(
    architecture, redis_server, workers
):
    worker = workers("w1", concurrency=2, EVSTUDY_TEST_RUN_DELAY_S="1")
    study = make_study(architecture, ["braking", "ivm60", "50-70"])
    runs = study_services.submit_study(study)
    assert len(runs) == 6
    wait_until(
        lambda: Run.objects.filter(study=study, status="succeeded").exists(),
        30,
        what="the first run to finish",
    )
    assert Run.objects.filter(study=study, status="queued").exists()

    redis_server.stop()
    time.sleep(2)
    redis_server.start()

    assert transport.wait_for([r.id for r in runs], timeout_s=60), worker.log()
    assert_every_run_done_once(runs, worker.log())
    study = Study.objects.get(pk=study.pk)
    assert (study.status, study.progress) == ("succeeded", 100)
