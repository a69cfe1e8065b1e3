"""Evidence through the API: attach a run or a test log, read the requirement's status."""

import pytest
from django.core.files.uploadedfile import SimpleUploadedFile

from requirements_db.models import TestLog, Verification
from tests.requirements_factories import ivm60_requirement_and_case
from tradestudy.jobs import runs as run_jobs

pytestmark = pytest.mark.django_db


@pytest.fixture
def case(db):
    return ivm60_requirement_and_case(6.5)[1]


def test_it_judges_a_run_attached_to_a_test_case(api, case, architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "ivm60").id)
    response = api.post(
        "/api/v1/verifications/", {"test_case": case.pk, "run": str(run.pk)}, format="json"
    )
    assert response.status_code == 201, response.content
    body = response.json()
    expected = "passed" if run.results["ivm60_s"] <= 6.5 else "failed"
    assert (body["verdict"], body["stale"]) == (expected, False)
    assert body["measured_value"] == pytest.approx(run.results["ivm60_s"])
    requirement = case.requirements.get()
    status = api.get(f"/api/v1/requirements/{requirement.pk}/").json()["status"]
    assert status == ("verified" if expected == "passed" else "failed")
    chain = api.get(f"/api/v1/requirements/{requirement.pk}/evidence/").json()
    assert chain["cases"][0]["architecture"] == architecture.name


def test_it_judges_an_uploaded_test_log(api, case):
    file = SimpleUploadedFile("log.csv", b"metric,value,unit\nivm60_s,6.9,s\n")
    log = api.post("/api/v1/test-logs/upload/", {"name": "track", "file": file}, format="multipart")
    assert log.status_code == 201, log.content
    response = api.post(
        "/api/v1/verifications/",
        {"test_case": case.pk, "test_log": log.json()["id"]},
        format="json",
    )
    assert response.json()["verdict"] == "failed"
    counts = api.get("/api/v1/requirements/status-counts/").json()
    assert counts == {"verified": 0, "failed": 1, "not_verified": 0, "stale": 0}
    failed = api.get("/api/v1/requirements/?status=failed").json()
    assert [r["identifier"] for r in failed["results"]] == ["PSC-PERF-001"]


def test_it_names_the_line_of_a_bad_test_log(api):
    file = SimpleUploadedFile("log.csv", b"metric,value\nivm60_s,6.9\nmoon,1\n")
    response = api.post(
        "/api/v1/test-logs/upload/", {"name": "x", "file": file}, format="multipart"
    )
    assert response.status_code == 400
    assert response.json()["file"][0].startswith("line 3: unknown metric 'moon'")
    assert TestLog.objects.count() == 0


@pytest.mark.parametrize(
    ("body", "field"),
    [({}, "non_field_errors"), ({"run": "00000000-0000-0000-0000-000000000000"}, "run")],
)
def test_it_names_what_is_wrong_with_the_evidence(api, case, body, field):
    response = api.post("/api/v1/verifications/", {"test_case": case.pk, **body}, format="json")
    assert response.status_code == 400
    assert field in response.json()
    assert Verification.objects.count() == 0


def test_it_refuses_a_run_without_the_metric(api, case, architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "braking").id)
    response = api.post(
        "/api/v1/verifications/", {"test_case": case.pk, "run": str(run.pk)}, format="json"
    )
    assert response.status_code == 400
    assert response.json() == {"run": ["a braking run has no ivm60_s result for TC-PERF-001"]}
