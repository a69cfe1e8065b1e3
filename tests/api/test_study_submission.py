"""POST /api/v1/studies/ answers 202; the study lists its runs and its progress."""

import csv
import io

import pytest

from tradestudy.models import Run, Study

pytestmark = pytest.mark.django_db


def test_it_queues_one_run_per_combination(api, architecture, no_dispatch):
    body = {
        "architectures": [architecture.pk],
        "tests": ["udds", "hwfet"],
        "strategies": ["FR", "TA"],
        "regen": [True, False],
    }
    response = api.post("/api/v1/studies/", body, format="json")
    assert response.status_code == 202, response.content
    study = Study.objects.get()
    assert response["Location"] == f"/api/v1/studies/{study.uuid}/"
    data = response.json()
    assert (data["status"], data["progress"], len(data["runs"])) == ("queued", 0, 8)
    assert data["runs_by_status"]["queued"] == 8
    assert sorted(no_dispatch) == sorted(Run.objects.values_list("id", flat=True))


def test_it_runs_a_study_and_reports_its_progress(api, architecture, runner):
    body = {"architectures": [architecture.pk], "tests": ["ivm60", "braking"], "regen": [True]}
    location = api.post("/api/v1/studies/", body, format="json")["Location"]
    assert runner.join(timeout_s=60)
    study = api.get(location).json()
    assert (study["status"], study["progress"]) == ("succeeded", 100)
    assert {run["status"] for run in study["runs"]} == {"succeeded"}
    table = api.get(study["links"]["results_csv"]).content.decode()
    rows = list(csv.DictReader(io.StringIO(table)))
    assert [row["test"] for row in rows] == ["braking", "ivm60"]
    assert float(rows[1]["ivm60_s"]) > 0
    runs = api.get(study["links"]["runs"]).json()
    assert runs["count"] == 2


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"strategies": ["FR", "XX"]}, "strategies"),
        ({"tests": []}, "tests"),
        ({"architectures": [999999]}, "architectures"),
        ({"regen": ["sometimes"]}, "regen"),
    ],
)
def test_it_names_the_bad_field_and_writes_nothing(api, architecture, no_dispatch, change, field):
    body = {"architectures": [architecture.pk], "tests": ["udds"], **change}
    response = api.post("/api/v1/studies/", body, format="json")
    assert response.status_code == 400
    assert field in response.json(), response.json()
    assert (Study.objects.count(), Run.objects.count(), no_dispatch) == (0, 0, [])


def test_it_refuses_a_study_too_large_for_one_request(api, architecture, no_dispatch):
    body = {
        "architectures": [architecture.pk],
        "tests": ["udds"] * 1,
        "strategies": ["FR", "TA", "PO"],
        "regen": [True, False],
    }
    from tradestudy.studies import services as study_services

    study_services.MAX_RUNS_PER_STUDY, saved = 5, study_services.MAX_RUNS_PER_STUDY
    try:
        response = api.post("/api/v1/studies/", body, format="json")
    finally:
        study_services.MAX_RUNS_PER_STUDY = saved
    assert response.status_code == 400
    assert response.json() == {"non_field_errors": ["6 runs; at most 5 per study"]}
