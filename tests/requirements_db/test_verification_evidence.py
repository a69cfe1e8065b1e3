"""Attaching a run or a test log to a test case computes the verdict on the value measured."""

import pytest
from django.core.exceptions import ValidationError

from requirements_db.models import TestLog
from requirements_db.verification import verify_with_run, verify_with_test_log
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.jobs import runs as run_jobs

pytestmark = pytest.mark.django_db


@pytest.fixture
def architecture():
    return architecture_from_spec(vehicle_document())


@pytest.fixture
def ivm60_run(architecture):
    return run_jobs.execute_run(run_jobs.queue_run(architecture, "ivm60", strategy="FR").id)


def test_it_judges_a_run_on_the_test_cases_metric(test_case, ivm60_run):
    verification = verify_with_run(test_case, ivm60_run)
    value = ivm60_run.results["ivm60_s"]
    assert verification.measured_value == pytest.approx(value)
    assert verification.verdict == ("passed" if value <= 6.5 else "failed")
    assert (verification.metric, verification.comparator, verification.threshold) == (
        "ivm60_s",
        "<=",
        6.5,
    )


def test_it_fails_a_run_that_misses_the_threshold(test_case, ivm60_run):
    test_case.threshold = 1.0
    test_case.save()
    assert verify_with_run(test_case, ivm60_run).verdict == "failed"


def test_it_finds_the_metric_in_the_results_of_all(test_case, architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "all", strategy="FR").id)
    verification = verify_with_run(test_case, run)
    assert verification.measured_value == pytest.approx(run.results["ivm60"]["ivm60_s"])


def test_it_refuses_a_run_without_the_metric(test_case, architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "braking").id)
    with pytest.raises(ValidationError) as caught:
        verify_with_run(test_case, run)
    assert caught.value.message_dict == {
        "run": ["a braking run has no ivm60_s result for TC-PERF-001"]
    }


def test_it_refuses_a_run_that_has_not_succeeded(test_case, architecture):
    run = run_jobs.queue_run(architecture, "ivm60")
    with pytest.raises(ValidationError) as caught:
        verify_with_run(test_case, run)
    assert list(caught.value.message_dict) == ["run"]


def test_it_judges_an_uploaded_test_log(test_case):
    log = TestLog.objects.create(name="track day", values={"ivm60_s": 6.2, "mpge": 101.0})
    verification = verify_with_test_log(test_case, log)
    assert (verification.verdict, verification.measured_value) == ("passed", 6.2)
    assert verification.source == "test_log"


def test_it_refuses_a_test_case_without_a_criterion(leg, ivm60_run):
    from requirements_db.models import TestCase

    case = TestCase.objects.create(identifier="TC-X", title="inspection", leg=leg)
    with pytest.raises(ValidationError) as caught:
        verify_with_run(case, ivm60_run)
    assert list(caught.value.message_dict) == ["test_case"]
