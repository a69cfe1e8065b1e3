"""POST /api/v1/test-cases/<id>/run-scenario/ runs the case's scenario and answers the
evidence; a case without a scenario is refused naming the field."""

import pytest

from requirements_db.models import Requirement, TestCase, TestLeg, Verification

pytestmark = pytest.mark.django_db


@pytest.fixture
def leg():
    return TestLeg.objects.create(identifier="TL-SAFE", name="Safety", kind="systems_safety")


def test_it_runs_the_scenario_and_answers_201(api, leg):
    case = TestCase.objects.create(
        identifier="TC-SAFE-002",
        title="Iso",
        leg=leg,
        scenario="pm_isolation_fault_inhibits_power_up",
    )
    requirement = Requirement.objects.create(
        identifier="PSC-PM-002", title="t", text="t", category="safety"
    )
    case.requirements.add(requirement)
    response = api.post(f"/api/v1/test-cases/{case.pk}/run-scenario/")
    assert response.status_code == 201, response.content
    body = response.json()
    assert body["verdict"] == "passed" and body["scenario"] == case.scenario
    assert body["results"]["passed"] is True and body["stale"] is False
    assert len(body["scenario_sha256"]) == 64
    assert response["Location"] == f"/api/v1/verifications/{body['id']}/"
    status = api.get(f"/api/v1/requirements/{requirement.pk}/").json()["status"]
    assert status == "verified"


def test_it_refuses_a_case_without_a_scenario(api, leg):
    case = TestCase.objects.create(identifier="TC-X", title="x", leg=leg)
    response = api.post(f"/api/v1/test-cases/{case.pk}/run-scenario/")
    assert response.status_code == 400
    assert "scenario" in response.json()
    assert Verification.objects.count() == 0


def test_it_refuses_an_outsider(outsider_api, leg):
    case = TestCase.objects.create(
        identifier="TC-X", title="x", leg=leg, scenario="pm_power_up_nominal"
    )
    assert outsider_api.post(f"/api/v1/test-cases/{case.pk}/run-scenario/").status_code == 401
