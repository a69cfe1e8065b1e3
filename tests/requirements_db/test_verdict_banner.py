"""A failed verdict is never shown in a success banner: attaching a run or a validation, or
running scenarios, reports a pass as a success and a failure as a warning."""

import pytest
from django.contrib.auth import get_user_model
from django.contrib.messages import get_messages
from django.test import Client

from requirements_db.models import Requirement, TestCase, TestLeg
from tests.members import join
from tests.requirements_factories import (
    architecture_named,
    ivm60_requirement_and_case,
    succeeded_run,
)
from tradestudy.models import DriveLog, ValidationRun

pytestmark = pytest.mark.django_db


@pytest.fixture
def client():
    client = Client()
    client.force_login(join(get_user_model().objects.create_user("editor")))
    return client


def banners(response) -> list[tuple[str, str]]:
    return [(m.level_tag, m.message) for m in get_messages(response.wsgi_request)]


@pytest.mark.parametrize(("ivm60_s", "level"), [(6.1, "success"), (7.2, "warning")])
def test_it_reports_an_attached_runs_verdict_at_its_level(client, ivm60_s, level):
    requirement, case = ivm60_requirement_and_case(6.5)
    run = succeeded_run(architecture_named("Arch 1"), {"ivm60_s": ivm60_s})
    response = client.post(
        f"/requirements/{requirement.pk}/test-cases/{case.pk}/attach-run/",
        {f"case-{case.pk}-run": run.pk},
    )
    assert response.status_code == 302
    [(tag, text)] = banners(response)
    verdict = "Passed" if level == "success" else "Failed"
    assert (tag, text.split(" (")[0]) == (level, f"TC-PERF-001: {verdict} on Arch 1")


@pytest.mark.parametrize(("nccp", "level"), [(0.95, "success"), (0.5, "warning")])
def test_it_reports_an_attached_validations_verdict_at_its_level(client, nccp, level):
    architecture = architecture_named("Arch 1")
    log = DriveLog.objects.create(
        name="drive", samples=2, duration_s=1, signals=[], names=[], data=b""
    )
    job = ValidationRun.objects.create(
        architecture=architecture,
        log=log,
        spec=architecture.to_spec(),
        status="succeeded",
        results={"figures": {"nccp_min": nccp}},
    )
    leg = TestLeg.objects.create(identifier="TL-CAL", name="Calibration", kind="calibration")
    case = TestCase.objects.create(
        identifier="TC-VAL-001",
        title="Fidelity",
        leg=leg,
        metric="nccp_min",
        comparator=">=",
        threshold=0.85,
    )
    case.requirements.set(
        [Requirement.objects.create(identifier="R-1", title="Fidelity", text="-")]
    )
    response = client.post(f"/validations/{job.pk}/attach/", {"test_case": case.pk})
    assert response.status_code == 302
    [(tag, _)] = banners(response)
    assert tag == level


def test_it_warns_when_a_scenario_run_fails(client, monkeypatch):
    import simcore

    real = simcore.run_scenario

    def failing(document):
        result = real(document)
        result.passed = False
        return result

    _, case = ivm60_requirement_and_case(6.5)
    case.scenario = "pm_power_up_nominal"
    case.save()
    # each banner is the newest one: the earlier ones wait for a page to show them
    passed = client.post(f"/test-cases/{case.pk}/run-scenario/")
    assert banners(passed)[-1][0] == "success"
    monkeypatch.setattr(simcore, "run_scenario", failing)
    failed = client.post(f"/test-cases/{case.pk}/run-scenario/")
    assert banners(failed)[-1][0] == "warning"
    case.title = "IVM-60, changed"  # the verdict goes stale: "Run scenarios" runs it again
    case.save()
    every = client.post("/requirements/scenarios/run/", {"project": case.leg.project_id})
    assert banners(every)[-1] == ("warning", "1 scenario run, 1 failed")
