"""A status is computed for one architecture: a test case is judged on the newest evidence of
that architecture or of none, so attaching another architecture's run never replaces it."""

import pytest

from requirements_db.models import Requirement, TestLog
from requirements_db.status import (
    all_requirement_statuses,
    case_evidence,
    design_of_record_statuses,
    requirement_status,
)
from requirements_db.verification import verify_scenarios, verify_with_run, verify_with_test_log
from tests.requirements_factories import (
    architecture_named,
    ivm60_requirement_and_case,
    succeeded_run,
)

pytestmark = pytest.mark.django_db


@pytest.fixture
def plan():
    return ivm60_requirement_and_case(6.5)


@pytest.fixture
def arch1():
    return architecture_named("Arch 1")


@pytest.fixture
def arch2():
    return architecture_named("Arch 2")


def test_it_keeps_architecture_1s_evidence_when_architecture_2s_run_is_attached(plan, arch1, arch2):
    requirement, case = plan
    first = verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))
    second = verify_with_run(case, succeeded_run(arch2, {"ivm60_s": 7.2}))
    assert (first.architecture, second.architecture) == (arch1, arch2)

    assert case_evidence(case, arch1).verification == first
    assert requirement_status(requirement, architecture=arch1).status == "verified"
    assert case_evidence(case, arch2).verification == second
    assert requirement_status(requirement, architecture=arch2).status == "failed"
    # asked for no architecture, the newest evidence of any counts, as before
    assert requirement_status(requirement).status == "failed"


def test_it_computes_every_status_together_by_the_same_rule(plan, arch1, arch2):
    requirement, case = plan
    verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))
    verify_with_run(case, succeeded_run(arch2, {"ivm60_s": 7.2}))
    for architecture, expected in ((arch1, "verified"), (arch2, "failed"), (None, "failed")):
        together = all_requirement_statuses(Requirement.objects.all(), architecture=architecture)
        assert together[requirement.pk].status == expected
        assert requirement_status(requirement, architecture=architecture).status == expected


def test_it_counts_evidence_naming_no_architecture_for_every_architecture(plan, arch1, arch2):
    requirement, case = plan
    verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))
    bench = verify_with_test_log(case, TestLog.objects.create(name="rig", values={"ivm60_s": 7}))
    assert bench.architecture is None
    for architecture in (arch1, arch2, None):
        assert case_evidence(case, architecture).verification == bench
        assert requirement_status(requirement, architecture=architecture).status == "failed"
    # a test log of one architecture counts for that one only
    on_arch2 = TestLog.objects.create(name="track", values={"ivm60_s": 6.0}, architecture=arch2)
    verify_with_test_log(case, on_arch2)
    assert requirement_status(requirement, architecture=arch1).status == "failed"
    assert requirement_status(requirement, architecture=arch2).status == "verified"


def test_it_shows_each_project_the_status_of_its_design_of_record(plan, arch1, arch2):
    requirement, case = plan
    verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))
    verify_with_run(case, succeeded_run(arch2, {"ivm60_s": 7.2}))
    project = requirement.project
    every = Requirement.objects.all()
    assert design_of_record_statuses(every)[requirement.pk].status == "failed"  # none chosen
    project.design_of_record = arch1
    project.save()
    assert design_of_record_statuses(every)[requirement.pk].status == "verified"


def test_it_runs_an_outdated_scenario_only_once_whatever_runs_are_attached(arch1):
    _, case = ivm60_requirement_and_case(6.5)
    case.scenario = "pm_power_up_nominal"
    case.save()
    made = verify_scenarios()
    assert [v.architecture for v in made] == [None]
    # a newer run of one architecture neither hides the current scenario verdict nor forces
    # it to run again
    verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))
    assert verify_scenarios() == []
    assert len(verify_scenarios(only_outdated=False)) == 1
