"""The design of record on the dashboard: every member sees it, an owner chooses it among the
project's architectures, an editor, a viewer and an outsider may not, and another project's
architecture is refused on the field."""

import pytest
from django.contrib.auth import get_user_model
from django.core.exceptions import ValidationError
from django.test import Client

from evstudy.projects import services
from evstudy.projects.models import Project, Role
from tests.members import join
from tests.requirements_factories import architecture_named

pytestmark = pytest.mark.django_db

FIELD = "project-{pk}-design_of_record"


@pytest.fixture
def world():
    p, q = Project.objects.create(name="P"), Project.objects.create(name="Q")
    users = {}
    for role in ("owner", "editor", "viewer"):
        users[role] = join(get_user_model().objects.create_user(role), role, p)
    users["outsider"] = join(get_user_model().objects.create_user("outsider"), Role.OWNER, q)
    join(users["owner"], Role.OWNER, q)  # sees Q's architectures too
    return {
        "p": p,
        "q": q,
        "users": users,
        "arch1": architecture_named("Arch 1", p),
        "arch2": architecture_named("Arch 2", p),
        "arch_q": architecture_named("Arch Q", q),
    }


def client_of(user) -> Client:
    client = Client()
    client.force_login(user)
    return client


def choose(world, role, architecture):
    p = world["p"]
    return client_of(world["users"][role]).post(
        f"/requirements/projects/{p.pk}/design-of-record/",
        {FIELD.format(pk=p.pk): architecture.pk, "next": f"/requirements/?project={p.pk}"},
    )


def test_it_lets_an_owner_choose_the_design_of_record(world):
    response = choose(world, "owner", world["arch2"])
    assert response.status_code == 302
    assert response["Location"] == f"/requirements/?project={world['p'].pk}"
    world["p"].refresh_from_db()
    assert world["p"].design_of_record == world["arch2"]
    page = client_of(world["users"]["owner"]).get(f"/requirements/?project={world['p'].pk}")
    html = page.content.decode()
    assert 'Design of record: <strong class="design-name">Arch 2</strong>' in html
    assert f'name="{FIELD.format(pk=world["p"].pk)}"' in html


@pytest.mark.parametrize(("role", "status"), [("editor", 403), ("viewer", 403), ("outsider", 404)])
def test_it_refuses_everyone_but_an_owner(world, role, status):
    services.choose_design_of_record(world["p"], world["arch1"])
    assert choose(world, role, world["arch2"]).status_code == status
    world["p"].refresh_from_db()
    assert world["p"].design_of_record == world["arch1"]


@pytest.mark.parametrize("role", ["editor", "viewer"])
def test_it_shows_members_who_are_not_owners_the_choice_read_only(world, role):
    services.choose_design_of_record(world["p"], world["arch1"])
    page = client_of(world["users"][role]).get(f"/requirements/?project={world['p'].pk}")
    html = page.content.decode()
    assert 'Design of record: <strong class="design-name">Arch 1</strong>' in html
    assert "design-of-record-form" not in html
    assert "only an owner of the project chooses it" in html


def test_it_says_when_a_project_has_no_design_of_record(world):
    page = client_of(world["users"]["viewer"]).get(f"/requirements/?project={world['p'].pk}")
    html = page.content.decode()
    assert 'Design of record: <strong class="design-name">none</strong>' in html
    assert "statuses follow the newest evidence of any architecture" in html


def test_it_refuses_another_projects_architecture_on_the_field(world):
    response = choose(world, "owner", world["arch_q"])
    assert response.status_code == 400
    assert f'data-field="{FIELD.format(pk=world["p"].pk)}"' in response.content.decode()
    world["p"].refresh_from_db()
    assert world["p"].design_of_record is None
    with pytest.raises(ValidationError) as caught:
        services.choose_design_of_record(world["p"], world["arch_q"])
    assert list(caught.value.message_dict) == ["design_of_record"]
    world["p"].design_of_record = world["arch_q"]
    with pytest.raises(ValidationError, match="not an architecture of this project"):
        world["p"].full_clean()
