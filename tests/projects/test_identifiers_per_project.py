"""Requirement, test-leg and test-case identifiers are unique within a project: two projects
hold the same requirement set side by side, each with its own rows."""

from __future__ import annotations

from pathlib import Path

import pytest
from django.contrib.auth import get_user_model
from django.core.files.uploadedfile import SimpleUploadedFile

from evstudy.projects.models import Project, Role, default_project
from requirements_db import interchange
from requirements_db.models import Requirement, TestCase, TestLeg
from requirements_db.services import load_requirement_set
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
