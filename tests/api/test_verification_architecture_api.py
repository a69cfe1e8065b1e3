"""Evidence through the API names the architecture it was judged on: ``architecture`` (its id)
and ``architecture_name``, null for a test log of no architecture; the list filters by it."""

import pytest

from requirements_db.models import TestLog
from tests.requirements_factories import (
    architecture_named,
    ivm60_requirement_and_case,
    succeeded_run,
)

pytestmark = pytest.mark.django_db


@pytest.fixture
def case(db):
    return ivm60_requirement_and_case(6.5)[1]


def attach(api, case, **source):
    response = api.post("/api/v1/verifications/", {"test_case": case.pk, **source}, format="json")
    assert response.status_code == 201, response.content
    return response.json()


def test_it_gives_the_architecture_of_each_piece_of_evidence(api, case):
    arch1, arch2 = architecture_named("Arch 1"), architecture_named("Arch 2")
    on_arch1 = attach(api, case, run=str(succeeded_run(arch1, {"ivm60_s": 6.1}).pk))
    on_arch2 = attach(api, case, run=str(succeeded_run(arch2, {"ivm60_s": 7.2}).pk))
    bench = attach(
        api, case, test_log=TestLog.objects.create(name="rig", values={"ivm60_s": 6.0}).pk
    )
    assert (on_arch1["architecture"], on_arch1["architecture_name"]) == (arch1.pk, "Arch 1")
    assert (on_arch2["architecture"], on_arch2["architecture_name"]) == (arch2.pk, "Arch 2")
    assert (bench["architecture"], bench["architecture_name"]) == (None, None)
    assert api.get(f"/api/v1/verifications/{on_arch2['id']}/").json()["architecture"] == arch2.pk
    listed = api.get("/api/v1/verifications/", {"architecture": arch1.pk}).json()["results"]
    assert [v["id"] for v in listed] == [on_arch1["id"]]


def test_it_judges_the_requirement_for_the_design_of_record(api, case):
    arch1, arch2 = architecture_named("Arch 1"), architecture_named("Arch 2")
    attach(api, case, run=str(succeeded_run(arch1, {"ivm60_s": 6.1}).pk))
    attach(api, case, run=str(succeeded_run(arch2, {"ivm60_s": 7.2}).pk))
    requirement = case.requirements.get()
    assert api.get(f"/api/v1/requirements/{requirement.pk}/").json()["status"] == "failed"
    requirement.project.design_of_record = arch1
    requirement.project.save()
    assert api.get(f"/api/v1/requirements/{requirement.pk}/").json()["status"] == "verified"
    counts = api.get("/api/v1/requirements/status-counts/").json()
    assert counts == {"verified": 1, "failed": 0, "not_verified": 0, "stale": 0}
    chain = api.get(f"/api/v1/requirements/{requirement.pk}/evidence/").json()
    assert (chain["design_of_record_name"], chain["cases"][0]["architecture"]) == (
        "Arch 1",
        "Arch 1",
    )
