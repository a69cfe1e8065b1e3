"""The project's design of record through /api/v1/projects/: every member reads it, an owner
sets it, an editor or a viewer may not (403) and an outsider does not see the project (404);
another project's architecture is a 400 naming the field, and nothing changes."""

import pytest
from django.contrib.auth import get_user_model

from evstudy.projects.models import Project, Role
from tests.api.conftest import client_for
from tests.members import join
from tests.requirements_factories import architecture_named

pytestmark = pytest.mark.django_db


@pytest.fixture
def world():
    p, q = Project.objects.create(name="P"), Project.objects.create(name="Q")
    people = {
        role: join(get_user_model().objects.create_user(role), role, p)
        for role in (Role.OWNER, Role.EDITOR, Role.VIEWER)
    }
    people["outsider"] = join(get_user_model().objects.create_user("outsider"), Role.OWNER, q)
    join(people[Role.OWNER], Role.OWNER, q)  # sees Q's architecture, which is still refused
    return {
        "p": p,
        "people": people,
        "arch1": architecture_named("Arch 1", p),
        "arch_q": architecture_named("Arch Q", q),
    }


def patch(world, who, architecture):
    return client_for(world["people"][who]).patch(
        f"/api/v1/projects/{world['p'].pk}/",
        {"design_of_record": architecture.pk if architecture else None},
        format="json",
    )


def test_it_lets_an_owner_set_and_clear_the_design_of_record(world):
    response = patch(world, Role.OWNER, world["arch1"])
    assert response.status_code == 200, response.content
    body = response.json()
    assert (body["design_of_record"], body["design_of_record_name"]) == (
        world["arch1"].pk,
        "Arch 1",
    )
    read = client_for(world["people"][Role.VIEWER]).get(f"/api/v1/projects/{world['p'].pk}/")
    assert read.json()["design_of_record_name"] == "Arch 1"
    cleared = patch(world, Role.OWNER, None)
    assert cleared.json()["design_of_record"] is None
    assert cleared.json()["design_of_record_name"] is None


@pytest.mark.parametrize(
    ("who", "status"), [(Role.EDITOR, 403), (Role.VIEWER, 403), ("outsider", 404)]
)
def test_it_refuses_everyone_but_an_owner(world, who, status):
    assert patch(world, who, world["arch1"]).status_code == status
    world["p"].refresh_from_db()
    assert world["p"].design_of_record is None


def test_it_names_the_field_for_another_projects_architecture(world):
    response = patch(world, Role.OWNER, world["arch_q"])
    assert response.status_code == 400
    assert list(response.json()) == ["design_of_record"]
    assert "not an architecture of this project" in response.json()["design_of_record"][0]
    world["p"].refresh_from_db()
    assert world["p"].design_of_record is None
    created = client_for(world["people"][Role.OWNER]).post(
        "/api/v1/projects/", {"name": "R", "design_of_record": world["arch1"].pk}, format="json"
    )
    assert created.status_code == 400 and list(created.json()) == ["design_of_record"]
    assert not Project.objects.filter(name="R").exists()
