"""One of two workers is killed (SIGKILL of the whole worker) while a study runs on both: its
runs come back once their messages are restored and are finished by the other worker; every
run ends once, none stays running."""

import pytest

from tests.faults.conftest import assert_every_run_done_once, make_study
from tests.tradestudy.jobs.celery_workers import wait_until
from tradestudy.jobs import transport
from tradestudy.models import Run, Study
from tradestudy.studies import services as study_services

pytestmark = pytest.mark.django_db(transaction=True)


def test_it_finishes_the_killed_workers_runs_on_the_other(architecture, workers):
    doomed = workers("doomed", concurrency=1, EVSTUDY_TEST_RUN_DELAY_S="2")
    survivor = workers("survivor", concurrency=1, EVSTUDY_TEST_RUN_DELAY_S="2")
    study = make_study(architecture, ["braking", "ivm60"])
    runs = study_services.submit_study(study)
    # Each worker takes one run at a time: with two running, one of them is the doomed one's.
    wait_until(
        lambda: Run.objects.filter(study=study, status="running").count() == 2,
        20,
        what="both workers to hold a run",
    )
    doomed.kill()

    assert transport.wait_for([r.id for r in runs], timeout_s=60), survivor.log()
    assert_every_run_done_once(runs, survivor.log())
    taken_over = Run.objects.filter(study=study, attempts=2)
    assert taken_over.count() >= 1
    assert Study.objects.get(pk=study.pk).status == "succeeded"
