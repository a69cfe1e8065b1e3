"""GET /api/v1/compliance/?architectures=...: each simulated test case of the architectures'
projects judged on each architecture's own figure, as JSON; a missing or malformed list is a
400 naming ``architectures``, and so is an architecture the user cannot see."""

from __future__ import annotations

from pathlib import Path

import pytest
from django.conf import settings
from django.contrib.auth import get_user_model

from evstudy.projects.models import Project, Role
from requirements_db.reference_data import load_reference_data
from tests.api.conftest import client_for
from tests.members import join
from tests.requirements_factories import architecture_named
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import Architecture

pytestmark = pytest.mark.django_db

URL = "/api/v1/compliance/"


@pytest.fixture
def reference():
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    arch1 = Architecture.objects.get(name__startswith="Architecture 1")
    arch2 = Architecture.objects.get(name__startswith="Architecture 2")
    runs = [run_jobs.execute_run(run_jobs.queue_run(a, "ivm60").id) for a in (arch1, arch2)]
    return arch1, arch2, runs


@pytest.fixture
def viewer(db):
    return join(get_user_model().objects.create_user("viewer"), Role.VIEWER)


@pytest.fixture
def outsider(db):
    """An owner of project Q only."""
    q = Project.objects.create(name="Q")
    return join(get_user_model().objects.create_user("outsider"), Role.OWNER, q)


def case_of(body: dict, identifier: str) -> dict:
    (found,) = [c for c in body["test_cases"] if c["identifier"] == identifier]
    return found


def test_it_gives_psc_perf_001_passed_by_architecture_1_and_failed_by_architecture_2(
    reference, viewer
):
    arch1, arch2, (run1, run2) = reference
    response = client_for(viewer).get(URL, {"architectures": f"{arch1.pk},{arch2.pk}"})
    assert response.status_code == 200, response.content
    body = response.json()
    assert [a["id"] for a in body["architectures"]] == [arch1.pk, arch2.pk]
    assert body["architectures"][0]["url"] == f"/api/v1/architectures/{arch1.pk}/"

    ivm = case_of(body, "TC-PERF-001")
    assert {k: ivm[k] for k in ("requirements", "test", "metric", "comparator", "unit")} == {
        "requirements": ["PSC-PERF-001"],
        "test": "ivm60",
        "metric": "ivm60_s",
        "comparator": "<=",
        "unit": "s",
    }
    assert ivm["threshold"] == 6.5 and ivm["title"] == "IVM to 60 mph"
    one, two = ivm["cells"]
    assert (one["architecture"], one["verdict"], one["status"]) == (arch1.pk, "passed", "passed")
    assert (two["architecture"], two["verdict"], two["status"]) == (arch2.pk, "failed", "failed")
    assert one["value"] == pytest.approx(run1.results["ivm60_s"])
    assert one["margin"] == pytest.approx(6.5 - one["value"]) and one["margin"] > 0
    assert two["margin"] == pytest.approx(6.5 - two["value"]) and two["margin"] < 0
    assert two["margin_pct"] == pytest.approx(100 * two["margin"] / 6.5)
    assert one["text"] == f"{one['value']:.2f} s"
    assert (one["current"], one["stale_reasons"]) == (True, [])
    assert one["run"]["id"] == str(run1.pk) and one["run"]["url"] == f"/api/v1/runs/{run1.pk}/"
    assert client_for(viewer).get(one["run"]["url"]).status_code == 200

    braking = case_of(body, "TC-PERF-003")["cells"][0]
    assert (braking["status"], braking["verdict"], braking["value"], braking["run"]) == (
        "not_run",
        None,
        None,
        None,
    )
    summaries = [a["summary"] for a in body["architectures"]]
    assert [(s["passed"], s["failed"], s["stale"]) for s in summaries] == [(1, 0, 0), (0, 1, 0)]
    assert body["left_out"]["scenario"] > 0
    assert not any(c["identifier"].startswith("TC-SAFE") for c in body["test_cases"])

    repeated = client_for(viewer).get(f"{URL}?architectures={arch1.pk}&architectures={arch2.pk}")
    assert repeated.json() == body


def test_it_gives_a_stale_figure_with_its_reasons_and_a_provisional_verdict(reference, viewer):
    arch1, _, _ = reference
    arch1.controller = {**(arch1.controller or {}), "regen": not arch1.regen}
    arch1.save()
    body = client_for(viewer).get(URL, {"architectures": arch1.pk}).json()
    (cell,) = case_of(body, "TC-PERF-001")["cells"]
    assert (cell["status"], cell["verdict"], cell["current"]) == ("stale", "passed", False)
    assert "controller.regen" in cell["stale_reasons"][0]
    assert body["architectures"][0]["summary"]["passed"] == 0


@pytest.mark.parametrize(
    "query", [{}, {"architectures": ""}, {"architectures": "one"}, {"architectures": "1,x"}]
)
def test_it_refuses_a_missing_or_malformed_list_naming_architectures(viewer, query):
    response = client_for(viewer).get(URL, query)
    assert response.status_code == 400
    assert list(response.json()) == ["architectures"], response.json()


def test_it_refuses_an_architecture_the_user_cannot_see(viewer, outsider):
    ours = architecture_named("Arch P")
    theirs = architecture_named("Arch Q", outsider.memberships.get().project)
    refused = client_for(outsider).get(URL, {"architectures": f"{theirs.pk},{ours.pk}"})
    assert refused.status_code == 400
    assert refused.json() == {"architectures": [f'Invalid pk "{ours.pk}" - object does not exist.']}
    missing = client_for(viewer).get(URL, {"architectures": "987654"})
    assert "does not exist" in missing.json()["architectures"][0]
    assert client_for(outsider).get(URL, {"architectures": theirs.pk}).status_code == 200
    assert client_for(None).get(URL, {"architectures": ours.pk}).status_code == 401
