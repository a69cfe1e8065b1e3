"""A study submitted over HTTP runs to completion on real Celery workers, and its results
verify requirements."""

import json
import urllib.request

import pytest
from django.contrib.auth import get_user_model

from evstudy.api.models import Token
from tests.members import join
from tests.requirements_factories import ivm60_requirement_and_case
from tradestudy.jobs import claims, transport
from tradestudy.models import Run

pytestmark = pytest.mark.django_db(transaction=True)


def call(live_server, key, method, path, body=None):
    request = urllib.request.Request(
        f"{live_server.url}{path}",
        method=method,
        data=json.dumps(body).encode() if body is not None else None,
        headers={"Authorization": f"Token {key}", "Content-Type": "application/json"},
    )
    with urllib.request.urlopen(request, timeout=30) as response:
        return response.status, response.headers, json.loads(response.read() or b"null")


@pytest.fixture
def requirement(db):
    return ivm60_requirement_and_case(7.0)[0]


def test_it_runs_a_study_on_the_workers_and_verifies_a_requirement(
    architecture, requirement, start_worker, live_server
):
    worker = start_worker("study", concurrency=2)
    _, key = Token.objects.issue(join(get_user_model().objects.create_user("ci")))
    body = {
        "architectures": [architecture.pk],
        "tests": ["ivm60", "udds"],
        "strategies": ["FR", "TA"],
        "regen": [True, False],
    }
    status, headers, study = call(live_server, key, "POST", "/api/v1/studies/", body)
    assert status == 202 and headers["Location"] == f"/api/v1/studies/{study['id']}/"
    assert len(study["runs"]) == 8

    assert transport.wait_for([run["id"] for run in study["runs"]], timeout_s=60), worker.log()
    _, _, study = call(live_server, key, "GET", headers["Location"])
    assert (study["status"], study["progress"]) == ("succeeded", 100)
    hosts = set(Run.objects.values_list("worker", flat=True))
    assert all(":" in host for host in hosts) and claims.worker_id() not in hosts

    ivm60 = next(run for run in study["runs"] if run["test"] == "ivm60")
    status, _, verification = call(
        live_server,
        key,
        "POST",
        "/api/v1/verifications/",
        {"test_case": requirement.test_cases.get().pk, "run": ivm60["id"]},
    )
    assert status == 201
    _, _, run = call(live_server, key, "GET", ivm60["links"]["self"])
    expected = "passed" if run["results"]["ivm60_s"] <= 7.0 else "failed"
    assert verification["verdict"] == expected
    _, _, shown = call(live_server, key, "GET", f"/api/v1/requirements/{requirement.pk}/")
    assert shown["status"] == ("verified" if expected == "passed" else "failed")
