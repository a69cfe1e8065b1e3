"""A model validation verifies a requirement: a test case judging ``nccp_min`` or
``nccp.<signal>`` takes a succeeded validation as evidence, which goes stale like a run's."""

import pytest
from django.core.exceptions import ValidationError
from django.db import IntegrityError, transaction

from requirements_db.models import Requirement, TestCase, TestLeg, Verification
from requirements_db.status import requirement_status
from requirements_db.verification import verify_with_run, verify_with_validation
from simcore.logdata import parse_log_csv
from tests.logged_drives import log_csv, scaled_noise_free
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.jobs import claims, transport
from tradestudy.jobs import runs as run_jobs
from tradestudy.validation import services as validation_services

pytestmark = pytest.mark.django_db


@pytest.fixture
def architecture(db):
    return architecture_from_spec(vehicle_document("arch2_aam_rwd"))


@pytest.fixture(autouse=True)
def held(monkeypatch):
    # jobs are executed by the test itself, not dispatched
    monkeypatch.setattr(transport, "dispatch", lambda ids, kind="run": None)


def validated(architecture, csv_text):
    log = validation_services.store_drive_log(parse_log_csv(csv_text, "drive"))
    job = validation_services.submit_validation(architecture, log)
    claims.process(job.pk, "validation")
    job.refresh_from_db()
    assert job.status == "succeeded", job.error
    return job


def case(metric, threshold=0.85, comparator=">="):
    leg, _ = TestLeg.objects.get_or_create(
        identifier="TL-CAL", defaults={"name": "Calibration", "kind": "calibration"}
    )
    requirement = Requirement.objects.create(
        identifier=f"PSC-VAL-{Requirement.objects.count() + 1:03d}",
        title="Model fidelity",
        text=f"The model reproduces logged drives: {metric} {comparator} {threshold}.",
        category="performance",
    )
    test_case = TestCase.objects.create(
        identifier=f"TC-VAL-{TestCase.objects.count() + 1:03d}",
        title="Validation on a logged drive",
        leg=leg,
        metric=metric,
        comparator=comparator,
        threshold=threshold,
    )
    test_case.requirements.set([requirement])
    return test_case, requirement


def test_it_verifies_a_requirement_on_the_lowest_nccp(architecture):
    job = validated(architecture, log_csv(architecture.to_spec(), noise={"battery_current_a": 2}))
    test_case, requirement = case("nccp_min")
    verification = verify_with_validation(test_case, job)
    assert verification.source == "validation"
    assert verification.measured_value == pytest.approx(job.figures["nccp_min"])
    assert verification.verdict == "passed"
    assert requirement_status(requirement).status == "verified"


def test_a_signal_the_model_misses_fails_its_case(architecture):
    clean = log_csv(architecture.to_spec(), ("battery_current_a", "battery_voltage_v"))
    job = validated(architecture, scaled_noise_free(clean, "battery_current_a", 1.5))
    current, requirement = case("nccp.battery_current_a", threshold=0.95)
    voltage, _ = case("nccp.battery_voltage_v", threshold=0.95)
    assert verify_with_validation(current, job).verdict == "failed"
    assert verify_with_validation(voltage, job).verdict == "passed"
    assert requirement_status(requirement).status == "failed"


def test_it_goes_stale_when_the_architecture_changes(architecture):
    job = validated(architecture, log_csv(architecture.to_spec()))
    test_case, requirement = case("correlation_coefficient_min", threshold=0.9)
    verify_with_validation(test_case, job)
    document = architecture.to_spec()
    document["body"]["mass_kg"] += 100
    architecture_from_spec(document, architecture=architecture)
    status = requirement_status(requirement)
    assert status.status == "stale"
    assert "changed after the validation" in status.cases[0].stale_reasons[0]


@pytest.mark.parametrize(
    ("metric", "words"),
    [("nccp.soc", "not logged"), ("ivm60_s", "not a validation figure")],
)
def test_it_refuses_a_metric_the_validation_does_not_give(architecture, metric, words):
    job = validated(architecture, log_csv(architecture.to_spec(), ("battery_current_a",)))
    test_case, _ = case(metric)
    with pytest.raises(ValidationError, match=words):
        verify_with_validation(test_case, job)
    assert not Verification.objects.exists()


def test_a_queued_validation_is_refused(architecture):
    log = validation_services.store_drive_log(
        parse_log_csv(log_csv(architecture.to_spec()), "drive")
    )
    job = validation_services.submit_validation(architecture, log)
    with pytest.raises(ValidationError, match="has not succeeded"):
        verify_with_validation(case("nccp_min")[0], job)


def test_evidence_is_exactly_one_kind(architecture):
    job = validated(architecture, log_csv(architecture.to_spec()))
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "ivm60").id)
    test_case, _ = case("nccp_min")
    with pytest.raises(IntegrityError), transaction.atomic():
        Verification.objects.create(
            test_case=test_case, run=run, validation=job, verdict="passed", metric="nccp_min"
        )
    ivm60_case, _ = case("ivm60_s", threshold=10, comparator="<=")
    assert verify_with_run(ivm60_case, run).source == "run"


def test_it_is_attached_over_the_api(architecture, django_user_model):
    from tests.api.conftest import client_for

    api = client_for(join(django_user_model.objects.create_user("qa")))
    job = validated(architecture, log_csv(architecture.to_spec()))
    test_case, requirement = case("nccp_min")
    response = api.post(
        "/api/v1/verifications/",
        {"test_case": test_case.pk, "validation": str(job.pk)},
        format="json",
    )
    assert response.status_code == 201, response.content
    body = response.json()
    assert (body["validation"], body["verdict"], body["stale"]) == (str(job.pk), "passed", False)
    evidence = api.get(f"/api/v1/requirements/{requirement.pk}/evidence/").json()
    assert evidence["cases"][0]["architecture"] == architecture.name
    both = api.post(
        "/api/v1/verifications/",
        {"test_case": test_case.pk, "validation": str(job.pk), "test_log": 1},
        format="json",
    )
    assert both.status_code == 400
