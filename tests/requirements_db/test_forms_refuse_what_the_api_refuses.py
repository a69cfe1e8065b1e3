"""The requirements pages' forms refuse at submit what the API refuses, naming the field, with a
400 and nothing stored: a run that lacks the figure its test case judges, and a dashboard filter
the API's list would refuse (an unknown status, a project that is not the user's)."""

import pytest
from django.contrib.auth import get_user_model
from django.test import Client

from evstudy.projects.models import Project
from requirements_db.models import Verification
from tests.members import join
from tests.requirements_factories import (
    architecture_named,
    ivm60_requirement_and_case,
    succeeded_run,
)

pytestmark = pytest.mark.django_db


@pytest.fixture
def editor():
    client = Client()
    client.force_login(join(get_user_model().objects.create_user("editor")))
    return client


def test_it_refuses_a_run_without_the_figure_the_test_case_judges(editor):
    requirement, case = ivm60_requirement_and_case(6.5)
    # an "all" run is offered for an IVM-60 test case, but this one holds no IVM-60
    run = succeeded_run(architecture_named("Arch 1"), {"udds": {"mpge": 100}}, test="all")
    response = editor.post(
        f"/requirements/{requirement.pk}/test-cases/{case.pk}/attach-run/",
        {f"case-{case.pk}-run": run.pk},
    )
    assert response.status_code == 400
    html = response.content.decode()
    assert f'data-field="case-{case.pk}-run">this All tests run has no IVM to 60 mph' in html
    assert not Verification.objects.exists()
    # the API refuses the same run, on the same field
    api = editor.post(
        "/api/v1/verifications/",
        {"test_case": case.pk, "run": run.pk},
        content_type="application/json",
    )
    assert api.status_code == 400 and "run" in api.json()
    assert not Verification.objects.exists()


@pytest.mark.parametrize(
    ("query", "field"),
    [({"status": "not_a_status"}, "status"), ({"category": "software"}, "category")],
)
def test_it_names_a_filter_the_api_would_refuse(editor, query, field):
    ivm60_requirement_and_case(6.5)
    response = editor.get("/requirements/", query)
    assert response.status_code == 400
    assert f'data-field="{field}"' in response.content.decode()
    assert editor.get("/api/v1/requirements/", query).status_code == 400


def test_it_refuses_to_filter_on_a_project_of_someone_else(editor):
    elsewhere = Project.objects.create(name="Elsewhere")
    response = editor.get("/requirements/", {"project": elsewhere.pk})
    assert response.status_code == 400
    assert 'data-field="project"' in response.content.decode()
