"""A requirement's status rolls up from its evidence; evidence goes stale after changes."""

import pytest

import simcore
from requirements_db.models import Requirement, TestLog
from requirements_db.status import requirement_status, roll_up, staleness, status_counts
from requirements_db.verification import verify_with_run, verify_with_test_log
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import Run

pytestmark = pytest.mark.django_db


@pytest.fixture
def linked_case(test_case, requirement):
    test_case.requirements.set([requirement])
    return test_case


@pytest.fixture
def run():
    architecture = architecture_from_spec(vehicle_document())
    return run_jobs.execute_run(run_jobs.queue_run(architecture, "ivm60", strategy="FR").id)


def log(value):
    return TestLog.objects.create(name=f"log {value}", values={"ivm60_s": value})


@pytest.mark.parametrize(
    ("statuses", "expected"),
    [
        ([], "not_verified"),
        (["verified", "verified"], "verified"),
        (["verified", "not_verified"], "not_verified"),
        (["verified", "stale"], "stale"),
        (["stale", "failed"], "failed"),
    ],
)
def test_it_rolls_up_failed_before_stale_before_not_verified(statuses, expected):
    assert roll_up(statuses) == expected


def test_it_is_not_verified_without_evidence(requirement, linked_case):
    assert requirement_status(requirement).status == "not_verified"


def test_it_follows_the_newest_evidence(requirement, linked_case):
    verify_with_test_log(linked_case, log(7.0))
    assert requirement_status(requirement).status == "failed"
    verify_with_test_log(linked_case, log(6.0))
    assert requirement_status(requirement).status == "verified"


def test_it_goes_stale_when_the_requirement_changes(requirement, linked_case):
    verification = verify_with_test_log(linked_case, log(6.0))
    requirement.threshold = 6.0
    requirement.save()
    assert staleness(verification) == ["requirement PSC-PERF-001 changed after the verdict"]
    assert requirement_status(requirement).status == "stale"


def test_it_goes_stale_when_the_architecture_changes(requirement, linked_case, run):
    verification = verify_with_run(linked_case, run)
    assert staleness(verification) == []
    document = run.architecture.to_spec()
    document["body"]["mass_kg"] += 100
    architecture_from_spec(document, architecture=run.architecture)
    mass = document["body"]["mass_kg"]
    assert staleness(verification) == [
        f"architecture {run.architecture.name!r} changed after the run: "
        f"body.mass_kg {mass - 100:g} -> {mass:g}"
    ]
    assert requirement_status(requirement).status == "stale"


def test_it_goes_stale_when_simcore_changes(requirement, linked_case, run, monkeypatch):
    verification = verify_with_run(linked_case, run)
    monkeypatch.setattr(simcore, "__version__", "99.0")
    assert staleness(verification) == [
        f"simcore changed after the run ({run.simcore_version} -> 99.0)"
    ]


def test_it_rolls_up_a_parent_from_its_children(requirement, linked_case):
    parent = Requirement.objects.create(
        identifier="PSC-PERF", title="Performance", text="-", category="performance"
    )
    requirement.parent = parent
    requirement.save()
    verify_with_test_log(linked_case, log(6.0))
    assert requirement_status(parent).status == "verified"
    counts = status_counts()
    assert counts == {"verified": 2, "failed": 0, "not_verified": 0, "stale": 0}
    assert Run.objects.count() == 0
