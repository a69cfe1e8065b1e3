"""The dashboard, the traceability matrix and a requirement's page show the status for the
project's design of record, and say so; without one, the newest evidence of any architecture."""

import pytest
from django.contrib.auth import get_user_model
from django.test import Client

from evstudy.projects import services
from requirements_db.verification import verify_with_run
from tests.members import join
from tests.requirements_factories import (
    architecture_named,
    ivm60_requirement_and_case,
    succeeded_run,
)

pytestmark = pytest.mark.django_db


@pytest.fixture
def judged():
    """PSC-PERF-001 passes on Arch 1's run and fails on Arch 2's, attached after it."""
    requirement, case = ivm60_requirement_and_case(6.5)
    arch1, arch2 = architecture_named("Arch 1"), architecture_named("Arch 2")
    verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))
    verify_with_run(case, succeeded_run(arch2, {"ivm60_s": 7.2}))
    return requirement, arch1


@pytest.fixture
def client():
    client = Client()
    client.force_login(join(get_user_model().objects.create_user("viewer"), "viewer"))
    return client


def pages(client, requirement) -> dict[str, str]:
    return {
        "dashboard": client.get("/requirements/").content.decode(),
        "matrix": client.get("/requirements/matrix/").content.decode(),
        "detail": client.get(f"/requirements/{requirement.pk}/").content.decode(),
    }


def test_it_shows_the_status_of_the_design_of_record(judged, client):
    requirement, arch1 = judged
    services.choose_design_of_record(requirement.project, arch1)
    shown = pages(client, requirement)
    assert '<span class="badge verified req-status">Verified</span>' in shown["dashboard"]
    assert '<td><span class="badge verified">Verified</span></td>' in shown["matrix"]
    assert '<td class="verified" title="Verified">✓</td>' in shown["matrix"]
    assert 'id="requirement-status">Verified</span>' in shown["detail"]
    for html in (shown["dashboard"], shown["matrix"]):
        assert 'Design of record: <strong class="design-name">Arch 1</strong>' in html
    assert "Status of the design of record, <strong>Arch 1</strong>" in shown["detail"]
    assert '<td class="evidence-architecture">Arch 1</td>' in shown["detail"]


def test_it_falls_back_to_the_newest_evidence_without_a_design_of_record(judged, client):
    requirement, _ = judged
    shown = pages(client, requirement)
    assert '<span class="badge failed req-status">Failed</span>' in shown["dashboard"]
    assert '<td class="failed" title="Failed">✗</td>' in shown["matrix"]
    assert 'id="requirement-status">Failed</span>' in shown["detail"]
    for html in (shown["dashboard"], shown["matrix"]):
        assert "no design of record: statuses follow the newest evidence" in html
    assert "No design of record: the status follows the newest evidence" in shown["detail"]
