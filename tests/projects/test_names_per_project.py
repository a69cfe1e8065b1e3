"""Names and identifiers are the project's own: two projects hold the same requirement set,
architectures, studies and matrices of the same names side by side, each with its own rows; a
name twice in one project is refused naming the field."""

from __future__ import annotations

import uuid
from pathlib import Path

import pytest
from django.contrib.auth import get_user_model
from django.core.files.uploadedfile import SimpleUploadedFile

from evstudy.projects.models import Project, Role, default_project
from requirements_db import interchange
from requirements_db.models import Requirement, TestCase, TestLeg
from requirements_db.requirement_sets import load_requirement_set
from tests.api.conftest import client_for
from tests.members import join

pytestmark = pytest.mark.django_db

FIXTURE = (
    Path(__file__).resolve().parents[2] / "fixtures" / "requirements" / "psc_requirements.json"
)


@pytest.fixture
def two_projects():
    """The shipped set in the default project; a second project Q, empty; a user who edits
    both."""
    load_requirement_set(FIXTURE)
    q = Project.objects.create(name="Second vehicle")
    planner = get_user_model().objects.create_user("planner")
    join(planner, Role.EDITOR, default_project())
    join(planner, Role.EDITOR, q)
    return default_project(), q, client_for(planner)


def import_csv(api, text: str, project: Project):
    upload = SimpleUploadedFile("set.csv", text.encode(), content_type="text/csv")
    return api.post(
        "/api/v1/requirements/import/", {"file": upload, "project": project.pk}, format="multipart"
    )


def test_the_same_set_imports_into_a_second_project_with_rows_of_its_own(two_projects):
    p, q, api = two_projects
    text = interchange.export_text("csv", project=p.pk)
    first = import_csv(api, text, q)
    assert first.status_code == 200, first.content
    counts = {
        m: (m.objects.filter(**{m.project_path: p}).count())
        for m in (Requirement, TestLeg, TestCase)
    }
    for model, count in counts.items():
        assert model.objects.filter(**{model.project_path: q}).count() == count > 0
    # the two sets are the same text, and P's rows were not touched
    assert interchange.export_text("csv", project=q.pk) == text
    # importing again into Q changes nothing anywhere
    again = import_csv(api, text, q)
    assert again.json() == {"created": 0, "changed": 0}
    edited = Requirement.objects.get(project=q, identifier="PSC-PERF-001")
    edited.title = "Q's own wording"
    edited.save()
    assert Requirement.objects.get(project=p, identifier="PSC-PERF-001").title != edited.title


def test_an_identifier_is_refused_twice_in_a_project_and_allowed_in_another(two_projects):
    p, q, api = two_projects
    body = {"identifier": "PSC-PERF-001", "title": "t", "text": "x", "category": "performance"}
    refused = api.post("/api/v1/requirements/", {**body, "project": p.pk}, format="json")
    assert refused.status_code == 400 and "identifier" in refused.json(), refused.json()
    made = api.post("/api/v1/requirements/", {**body, "project": q.pk}, format="json")
    assert made.status_code == 201, made.content
    leg_body = {"identifier": "TL-PERF", "name": "Performance", "kind": "performance"}
    assert api.post("/api/v1/test-legs/", {**leg_body, "project": p.pk}).status_code == 400
    leg = api.post("/api/v1/test-legs/", {**leg_body, "project": q.pk}, format="json")
    assert leg.status_code == 201, leg.content
    # a test case: its project is its leg's
    p_leg = TestLeg.objects.create(identifier="TL-OTHER", name="Other", kind="performance")
    case = {"identifier": "TC-PERF-001", "title": "t"}
    in_p = api.post("/api/v1/test-cases/", {**case, "leg": p_leg.pk}, format="json")
    assert in_p.status_code == 400 and "identifier" in in_p.json(), in_p.json()
    in_q = api.post("/api/v1/test-cases/", {**case, "leg": leg.json()["id"]}, format="json")
    assert in_q.status_code == 201, in_q.content
    assert TestCase.objects.filter(identifier="TC-PERF-001").count() == 2


def test_names_are_unique_within_a_project_only(two_projects, no_dispatch):
    from tests.tradestudy.jobs.conftest import vehicle_document
    from tradestudy.models import Architecture, RiskMatrix, Study

    p, q, api = two_projects
    document = vehicle_document()
    made = {}
    for project in (p, q):
        response = api.post(f"/api/v1/architectures/?project={project.pk}", document, format="json")
        assert response.status_code == 201, response.content
        made[project] = response.json()["id"]
    again = api.post(f"/api/v1/architectures/?project={q.pk}", document, format="json")
    assert again.status_code == 400 and "name" in again.json(), again.json()
    assert Architecture.objects.filter(name=document["name"]).count() == 2
    for project in (p, q):
        study = api.post(
            "/api/v1/studies/",
            {"name": "Baseline", "architectures": [made[project]], "tests": ["udds"]},
            format="json",
        )
        assert study.status_code == 202, study.content
        matrix = api.post(
            "/api/v1/risk-matrices/",
            {"name": "Baseline", "project": project.pk, "architectures": [made[project]]},
            format="json",
        )
        assert matrix.status_code == 201, matrix.content
    assert Study.objects.filter(name="Baseline").count() == 2
    assert RiskMatrix.objects.filter(name="Baseline").count() == 2
    twice = api.post(
        "/api/v1/studies/",
        {"name": "Baseline", "architectures": [made[q]], "tests": ["udds"]},
        format="json",
    )
    assert twice.status_code == 400 and "name" in twice.json()
    twice = api.post(
        "/api/v1/risk-matrices/",
        {"name": "Baseline", "project": q.pk, "architectures": [made[q]]},
        format="json",
    )
    assert twice.status_code == 400 and "name" in twice.json()


def test_the_reference_data_reloads_beside_another_projects_namesakes(settings):
    from evstudy.projects.models import Project
    from requirements_db.reference_data import load_reference_data
    from tradestudy.models import Architecture, RiskMatrix, Study

    fixtures = Path(settings.BASE_DIR) / "fixtures"
    load_reference_data(fixtures)
    q = Project.objects.create(name="Copy")
    originals = {
        Architecture: list(Architecture.objects.all()),
        RiskMatrix: list(RiskMatrix.objects.all()),
        Study: list(Study.objects.all()),
    }
    for model, rows in originals.items():
        for row in rows:  # the same names in Q
            copy = model.objects.get(pk=row.pk)
            copy.pk = copy.id = None
            copy.project = q
            if model is Study:
                copy.uuid = uuid.uuid4()
            copy.save()
    load_reference_data(fixtures)  # again: matches the default project's rows only
    for model, rows in originals.items():
        assert model.objects.filter(project=default_project()).count() == len(rows)
        assert model.objects.filter(project=q).count() == len(rows)
