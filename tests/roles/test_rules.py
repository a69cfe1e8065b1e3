"""The role rules the matrix does not show one request at a time: who deletes a job, leaving a
project, the last owner, the shared library, objects of two projects in one request, and where
a new architecture goes."""

from __future__ import annotations

import pytest
from django.contrib.auth import get_user_model

from evstudy.projects.models import Membership, Role
from requirements_db.models import Requirement, TestLog, Verification
from simcore.logdata import parse_log_csv
from tests.api.conftest import client_for
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.choices import RunStatus
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import (
    Architecture,
    Battery,
    CalibrationJob,
    DriveCycle,
    DriveUnit,
    RiskMatrix,
    Study,
    ValidationRun,
    VehicleBody,
)
from tradestudy.validation.services import store_drive_log

from .conftest import LOG_CSV, ROLES, World, key_of, row_counts, row_of

JOBS = {
    # kind of P's object -> its detail URL prefix
    "run": "/api/v1/runs/",
    "study": "/api/v1/studies/",
    "verification": "/api/v1/verifications/",
    "sweep": "/api/v1/sweeps/",
    "validation": "/api/v1/validations/",
    "calibration": "/api/v1/calibrations/",
    "drive_log": "/api/v1/drive-logs/",
    "test_log": "/api/v1/test-logs/",
}


def detail(kind: str, obj) -> str:
    return f"{JOBS[kind]}{key_of(obj)}/"


# ---------------------------------------------------------------------------------------------
# Jobs and evidence: their creator or an owner


@pytest.mark.parametrize("kind", JOBS)
def test_an_editor_cannot_delete_another_editors_job_but_an_owner_can(world, kind):
    job = world.get(kind)  # made by P's editor
    other = world.user("other-editor", Role.EDITOR)
    counts = row_counts()
    refused = client_for(other).delete(detail(kind, job))
    assert refused.status_code == 403, refused.content
    assert "owner" in refused.json()["detail"], refused.json()
    assert row_counts() == counts
    deleted = world.client("owner").delete(detail(kind, job))
    assert deleted.status_code == 204, deleted.content
    assert row_of(job) is None


@pytest.mark.parametrize("kind", ["run", "study", "verification"])
def test_a_creator_demoted_to_viewer_no_longer_deletes_their_job(world, kind):
    job = world.get(kind)
    Membership.objects.filter(user=world.users["editor"]).update(role=Role.VIEWER)
    response = world.client("editor").delete(detail(kind, job))
    assert response.status_code == 403, response.content
    assert row_of(job) is not None


def test_a_creator_deletes_their_own_job(world):
    run = world.get("run")
    assert world.client("editor").delete(detail("run", run)).status_code == 204
    assert row_of(run) is None


# ---------------------------------------------------------------------------------------------
# Members


@pytest.mark.parametrize("role", ["viewer", "editor"])
def test_a_member_can_leave_a_project(world, role):
    mine = Membership.objects.get(project=world.p, user=world.users[role])
    client = world.client(role)
    response = client.delete(f"/api/v1/memberships/{mine.pk}/")
    assert response.status_code == 204, response.content
    assert not Membership.objects.filter(pk=mine.pk).exists()
    projects = client.get("/api/v1/projects/").json()["results"]
    assert world.p.pk not in [p["id"] for p in projects]
    assert client.get(f"/api/v1/projects/{world.p.pk}/").status_code == 404


def test_the_last_owner_can_be_neither_demoted_nor_removed(world):
    owner = world.client("owner")
    mine = Membership.objects.get(project=world.p, user=world.users["owner"])
    url = f"/api/v1/memberships/{mine.pk}/"
    for response in (
        owner.patch(url, {"role": "editor"}, format="json"),
        owner.put(url, {"project": world.p.pk, "user": "owner", "role": "viewer"}, format="json"),
        owner.delete(url),
    ):
        assert response.status_code == 400, response.content
        assert "owner" in str(response.json()["role"]), response.json()
        mine.refresh_from_db()
        assert mine.role == Role.OWNER
    # with a second owner, the first may step down and then leave
    heir = Membership.objects.get(project=world.p, user=world.users["editor"])
    assert owner.patch(f"/api/v1/memberships/{heir.pk}/", {"role": "owner"}).status_code == 200
    assert owner.patch(url, {"role": "editor"}, format="json").status_code == 200
    assert world.client("editor").delete(url).status_code == 204
    assert list(world.p.memberships.filter(role=Role.OWNER)) == [heir]
    # ... and the new last owner is held to the same rule
    heir_url = f"/api/v1/memberships/{heir.pk}/"
    assert world.client("editor").delete(heir_url).status_code == 400


def test_an_owner_adds_changes_and_removes_members(world):
    owner = world.client("owner")
    newcomer = world.user("newcomer")
    added = owner.post(
        "/api/v1/memberships/",
        {"project": world.p.pk, "user": "newcomer", "role": "viewer"},
        format="json",
    )
    assert added.status_code == 201, added.content
    url = f"/api/v1/memberships/{added.json()['id']}/"
    assert client_for(newcomer).get(f"/api/v1/projects/{world.p.pk}/").json()["role"] == "viewer"
    assert owner.patch(url, {"role": "editor"}, format="json").json()["role"] == "editor"
    assert owner.delete(url).status_code == 204
    assert client_for(newcomer).get(f"/api/v1/projects/{world.p.pk}/").status_code == 404


# ---------------------------------------------------------------------------------------------
# The shared library

SHARED = {
    "drive-units": lambda: DriveUnit.objects.create(name="shared DU", peak_power_kw=80),
    "bodies": lambda: VehicleBody.objects.create(
        name="shared body",
        mass_kg=1800,
        drag_coefficient=0.3,
        frontal_area_m2=2.4,
        rolling_resistance_coefficient=0.009,
    ),
    "batteries": lambda: Battery.objects.create(name="shared pack", capacity_kwh=60),
    "cycles": lambda: DriveCycle.objects.create(
        name="shared cycle", time_s=[0, 1, 2], speed_mps=[0, 1, 2]
    ),
}
SHARED_CHANGE = {
    "drive-units": {"peak_power_kw": 90},
    "bodies": {"mass_kg": 1900},
    "batteries": {"capacity_kwh": 70},
    "cycles": {"description": "changed"},
}
SHARED_NEW = {
    "drive-units": {"name": "new shared DU", "peak_power_kw": 80},
    "bodies": {
        "name": "new shared body",
        "mass_kg": 1800,
        "drag_coefficient": 0.3,
        "frontal_area_m2": 2.4,
        "rolling_resistance_coefficient": 0.009,
    },
    "batteries": {"name": "new shared pack", "capacity_kwh": 60},
    "cycles": {"name": "new shared cycle", "time_s": [0, 1], "speed_mps": [0, 1]},
}


@pytest.mark.parametrize("prefix", SHARED)
def test_shared_library_rows_are_read_by_all_and_changed_by_superusers_only(world, prefix):
    row = SHARED[prefix]()
    assert row.project_id is None
    url = f"/api/v1/{prefix}/{row.pk}/"
    for role in ROLES:
        client = world.client(role)
        assert client.get(url).status_code == 200, role
        listed = client.get(f"/api/v1/{prefix}/").json()["results"]
        assert row.pk in [item["id"] for item in listed], role
        counts, before = row_counts(), row_of(row)
        for response in (
            client.patch(url, SHARED_CHANGE[prefix], format="json"),
            client.put(url, {**SHARED_NEW[prefix], "project": None}, format="json"),
            client.delete(url),
            client.post(
                f"/api/v1/{prefix}/", {**SHARED_NEW[prefix], "project": None}, format="json"
            ),
        ):
            assert response.status_code == 403, (role, response.content)
            assert "shared library" in response.json()["detail"]
        assert row_counts() == counts and row_of(row) == before, role
    admin = get_user_model().objects.create_superuser("admin", "admin@example.com", None)
    superuser = client_for(admin)
    assert superuser.patch(url, SHARED_CHANGE[prefix], format="json").status_code == 200
    created = superuser.post(
        f"/api/v1/{prefix}/", {**SHARED_NEW[prefix], "project": None}, format="json"
    )
    assert created.status_code == 201, created.content
    assert created.json()["project"] is None
    assert superuser.delete(url).status_code == 204


# ---------------------------------------------------------------------------------------------
# One request, two projects: a user who writes to both P and Q


def architecture_in(project, name: str) -> Architecture:
    document = vehicle_document()
    document["name"] = name
    return architecture_from_spec(document, project=project)


def succeeded_run_of(architecture):
    run = run_jobs.queue_run(architecture, "ivm60")
    run.status, run.results = RunStatus.SUCCEEDED, {"ivm60_s": 6.0}
    run.save()
    return run


@pytest.fixture
def both(world):
    """A client of a user who is an editor of P and of Q."""
    user = world.user("both", Role.EDITOR, world.p)
    join(user, Role.EDITOR, world.q)
    return client_for(user)


def test_a_study_cannot_mix_architectures_of_two_projects(world, both, no_dispatch):
    car_p, car_q = world.get("architecture"), architecture_in(world.q, "Arch Q")
    counts = row_counts()
    body = {"architectures": [car_p.pk, car_q.pk], "tests": ["ivm60"]}
    mixed = both.post("/api/v1/studies/", body, format="json")
    assert mixed.status_code == 400, mixed.content
    assert "project" in mixed.json()
    named = both.post("/api/v1/studies/", {**body, "project": world.p.pk}, format="json")
    assert named.status_code == 400, named.content
    assert "architectures" in named.json()
    assert row_counts() == counts and not Study.objects.exists()


def test_a_verification_cannot_use_a_run_of_another_project(world, both):
    case = world.get("test_case")
    run_q = succeeded_run_of(architecture_in(world.q, "Arch Q"))
    counts = row_counts()
    response = both.post(
        "/api/v1/verifications/", {"test_case": case.pk, "run": str(run_q.pk)}, format="json"
    )
    assert response.status_code == 400, response.content
    assert "run" in response.json()
    assert row_counts() == counts and not Verification.objects.exists()


def q_objects(world: World) -> dict:
    car = architecture_in(world.q, "Arch Q")
    return {
        "architecture": car,
        "run": succeeded_run_of(car),
        "cycle": DriveCycle.objects.create(
            name="Cycle Q", time_s=[0, 1, 2], speed_mps=[0, 1, 2], project=world.q
        ),
        "requirement": Requirement.objects.create(
            identifier="PSC-Q-1", title="q", text="q", category="performance", project=world.q
        ),
        "test_log": TestLog.objects.create(project=world.q, name="Q log", values={"ivm60_s": 6}),
        "drive_log": store_drive_log(parse_log_csv(LOG_CSV, name="Log Q"), project=world.q),
    }


# (URL, body from P's objects (w) and Q's (q), the field the 400 names)
CROSS = {
    "run on Q's cycle": (
        "/api/v1/runs/",
        lambda w, q: {
            "architecture": w.get("architecture").pk,
            "test": "cycle",
            "cycle": q["cycle"].pk,
        },
        "cycle",
    ),
    "verification with Q's test log": (
        "/api/v1/verifications/",
        lambda w, q: {"test_case": w.get("test_case").pk, "test_log": q["test_log"].pk},
        "test_log",
    ),
    "risk rating of Q's architecture": (
        "/api/v1/risk-ratings/",
        lambda w, q: {
            "risk_case": w.get("risk_case").pk,
            "architecture": q["architecture"].pk,
            "severity": 1,
            "occurrence": 1,
            "detection": 1,
        },
        "architecture",
    ),
    "trade-off score of Q's architecture": (
        "/api/v1/trade-off-scores/",
        lambda w, q: {
            "criterion": w.get("criterion").pk,
            "architecture": q["architecture"].pk,
            "value": 1,
        },
        "architecture",
    ),
    "risk matrix of Q's architecture in P": (
        "/api/v1/risk-matrices/",
        lambda w, q: {"name": "mixed", "project": w.p.pk, "architectures": [q["architecture"].pk]},
        "architectures",
    ),
    "test case in P for Q's requirement": (
        "/api/v1/test-cases/",
        lambda w, q: {
            "identifier": "TC-MIX",
            "title": "mixed",
            "leg": w.get("test_leg").pk,
            "requirements": [q["requirement"].pk],
        },
        "requirements",
    ),
    "validation on Q's drive log": (
        "/api/v1/validations/",
        lambda w, q: {"architecture": w.get("architecture").pk, "log": q["drive_log"].pk},
        "log",
    ),
    "drive log in P of Q's architecture": (
        "/api/v1/drive-logs/",
        lambda w, q: {
            "name": "mixed",
            "project": w.p.pk,
            "architecture": q["architecture"].pk,
            "csv": LOG_CSV,
        },
        "architecture",
    ),
    "calibration on Q's drive log": (
        "/api/v1/calibrations/",
        lambda w, q: {
            "architecture": w.get("architecture").pk,
            "parameters": ["battery.auxiliary_load_w"],
            "targets": [{"log": q["drive_log"].pk}],
        },
        "targets",
    ),
}


@pytest.mark.parametrize("case", CROSS)
def test_an_object_of_another_project_is_refused_in_a_body(world, both, no_dispatch, case):
    url, body, field = CROSS[case]
    data = body(world, q_objects(world))
    counts = row_counts()
    response = both.post(url, data, format="json")
    assert response.status_code == 400, response.content
    assert field in response.json(), response.json()
    assert row_counts() == counts


def test_an_outsider_cannot_calibrate_on_a_drive_log_of_p(world, no_dispatch):
    car_q = architecture_in(world.q, "Arch Q")
    log_p = world.get("drive_log")
    counts = row_counts()
    response = world.client("outsider").post(
        "/api/v1/calibrations/",
        {
            "architecture": car_q.pk,
            "parameters": ["battery.auxiliary_load_w"],
            "targets": [{"log": log_p.pk}],
        },
        format="json",
    )
    assert response.status_code == 400, response.content
    assert "targets" in response.json(), response.json()
    assert row_counts() == counts and not CalibrationJob.objects.exists()


def test_an_outsider_cannot_validate_on_a_drive_log_of_p(world, no_dispatch):
    car_q = architecture_in(world.q, "Arch Q")
    response = world.client("outsider").post(
        "/api/v1/validations/",
        {"architecture": car_q.pk, "log": world.get("drive_log").pk},
        format="json",
    )
    assert response.status_code == 400, response.content
    assert "does not exist" in str(response.json()["log"])
    assert not ValidationRun.objects.exists()


# ---------------------------------------------------------------------------------------------
# Where a new object goes


def new_document(name: str) -> dict:
    document = vehicle_document()
    document["name"] = name
    return document


def test_an_architecture_created_with_project_lands_there(world, both):
    for project in (world.q, world.p):
        name = f"Arch in {project.name}"
        response = both.post(
            f"/api/v1/architectures/?project={project.pk}", new_document(name), format="json"
        )
        assert response.status_code == 201, response.content
        assert response.json()["project"] == project.pk
        assert Architecture.objects.get(name=name).project_id == project.pk


def test_without_project_a_user_of_two_projects_is_asked_for_one(world, both):
    counts = row_counts()
    response = both.post("/api/v1/architectures/", new_document("Arch where"), format="json")
    assert response.status_code == 400, response.content
    assert "project" in response.json(), response.json()
    assert row_counts() == counts


def test_without_project_a_user_of_one_project_writes_to_it(world):
    response = world.client("outsider").post(
        "/api/v1/architectures/", new_document("Arch of Q"), format="json"
    )
    assert response.status_code == 201, response.content
    assert response.json()["project"] == world.q.pk


@pytest.mark.parametrize(
    ("url", "body"),
    [
        ("/api/v1/test-logs/", {"name": "log Q", "values": {"ivm60_s": 6.0}}),
        (
            "/api/v1/requirements/",
            {"identifier": "PSC-Q", "title": "q", "text": "q", "category": "performance"},
        ),
        ("/api/v1/test-legs/", {"identifier": "TL-Q", "name": "q", "kind": "performance"}),
    ],
)
def test_a_new_object_names_its_project_when_the_user_writes_to_two(world, both, url, body):
    counts = row_counts()
    response = both.post(url, body, format="json")
    assert response.status_code == 400, response.content
    assert "project" in response.json(), response.json()
    assert row_counts() == counts
    response = both.post(url, {**body, "project": world.q.pk}, format="json")
    assert response.status_code == 201, response.content
    assert response.json()["project"] == world.q.pk


def test_a_new_object_goes_to_the_project_of_what_it_refers_to(world, both):
    car_q = architecture_in(world.q, "Arch Q")
    response = both.post(
        "/api/v1/risk-matrices/", {"name": "RM Q", "architectures": [car_q.pk]}, format="json"
    )
    assert response.status_code == 201, response.content
    assert RiskMatrix.objects.get(name="RM Q").project_id == world.q.pk
