"""The reference study's runs judge the simulated test cases of the preferred architecture."""

import pytest

from requirements_db.status import requirement_status
from requirements_db.verification import verify_with_reference_runs
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.jobs import runs as run_jobs

pytestmark = pytest.mark.django_db


@pytest.fixture
def architecture():
    return architecture_from_spec(vehicle_document())


def test_it_judges_a_test_case_on_the_newest_run_of_its_test(architecture, test_case, requirement):
    test_case.requirements.set([requirement])
    # a run with an overridden strategy is not the reference run and is not used
    run_jobs.execute_run(run_jobs.queue_run(architecture, "ivm60", strategy="TA").id)
    assert verify_with_reference_runs(architecture) == []
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "ivm60").id)
    made = verify_with_reference_runs(architecture)
    assert [v.run_id for v in made] == [run.id]
    assert made[0].measured_value == pytest.approx(run.results["ivm60_s"])
    assert made[0].verdict == ("passed" if run.results["ivm60_s"] <= 6.5 else "failed")
    assert requirement_status(requirement).status in ("verified", "failed")
    # current evidence is not judged again
    assert verify_with_reference_runs(architecture) == []
    assert len(verify_with_reference_runs(architecture, only_outdated=False)) == 1
