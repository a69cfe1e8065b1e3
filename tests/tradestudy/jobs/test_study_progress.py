"""A study's status and progress follow from its runs."""

import pytest

from tradestudy.jobs import runs as run_jobs
from tradestudy.jobs import transport
from tradestudy.models import Run, Study
from tradestudy.studies import services as study_services

pytestmark = pytest.mark.django_db


@pytest.mark.parametrize(
    ("counts", "status"),
    [
        ({}, "succeeded"),
        ({"queued": 3}, "queued"),
        ({"queued": 2, "running": 1}, "running"),
        ({"queued": 2, "succeeded": 1}, "running"),
        ({"succeeded": 3}, "succeeded"),
        ({"succeeded": 2, "failed": 1}, "failed"),
    ],
)
def test_it_derives_the_study_status_from_its_runs(counts, status):
    assert study_services.study_status(counts) == status


def test_it_counts_the_share_of_runs_finished(architecture, monkeypatch):
    monkeypatch.setattr(transport, "dispatch", lambda ids: None)
    study = Study.objects.create(name="s", tests=["braking", "ivm60"], strategies=["FR", "TA"])
    study.architectures.set([architecture])
    runs = study_services.submit_study(study)
    study.refresh_from_db()
    assert (len(runs), study.status, study.progress) == (4, "queued", 0)

    run_jobs.execute_run(runs[0].id)
    study.refresh_from_db()
    assert (study.status, study.progress) == ("running", 25)
    assert study.started_at is not None and study.finished_at is None

    for run in runs[1:]:
        run_jobs.execute_run(run.id)
    study.refresh_from_db()
    assert (study.status, study.progress) == ("succeeded", 100)
    assert study.finished_at == max(
        Run.objects.filter(study=study).values_list("finished_at", flat=True)
    )
