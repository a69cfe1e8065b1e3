"""The project roles on every page, through Django's test client: an owner, an editor and a
viewer of project P see every page of P's objects, an outsider (the editor of another project)
gets a 404 on them and finds none of them in lists or form choices; every action is refused
to a viewer (403) and to an outsider (403 or 404, or the choice refused next to its field),
and changes nothing; editors create, owners manage the members."""

from __future__ import annotations

import pytest
from django.apps import apps

from evstudy.projects.models import Membership, Project, Role
from requirements_db.models import Verification
from tests.members import join
from tradestudy.models import Architecture, Run, Study, VehicleBody

from .team import make_team, user

pytestmark = pytest.mark.django_db

COUNTED_APPS = ("projects", "tradestudy", "requirements_db")


@pytest.fixture
def team(no_dispatch):
    return make_team()


def signed_in(client, person):
    client.force_login(person)
    return client


def row_counts() -> dict[str, int]:
    """How many rows each model of the study apps holds: an action refused changes none."""
    return {
        model._meta.label: model.objects.count()
        for label in COUNTED_APPS
        for model in apps.get_app_config(label).get_models()
    }


def offered(response, field: str, form: str = "form") -> list[str]:
    """The labels a form's choice field offers."""
    choices = response.context[form].fields[field].widget.choices
    return [str(label) for value, label in choices if value != ""]


def test_members_get_every_page(client, team):
    urls = [*team.detail_urls(), *team.list_urls(), team.compare_url()]
    for role in ("owner", "editor", "viewer"):
        signed_in(client, team.users[role])
        for url in urls:
            response = client.get(url)
            assert response.status_code == 200, (role, url)
        html = client.get("/studies/").content.decode()
        assert team.study.name in html and team.p.name in html, role


def test_an_outsider_gets_404_on_every_detail_page(client, team):
    signed_in(client, team.users["outsider"])
    for url in team.detail_urls():
        assert client.get(url).status_code == 404, url


def test_an_outsider_finds_none_of_the_projects_objects_in_lists_or_choices(client, team):
    signed_in(client, team.users["outsider"])
    for url in team.list_urls():
        response = client.get(url)
        assert response.status_code == 200, url
        if url == "/architectures/new/":
            continue  # the shared library's rows are named like the reference vehicles
        html = response.content.decode()
        for marker in team.markers():
            assert marker not in html, (url, marker)
    assert team.q_arch.name in client.get("/validations/new/").content.decode()
    for url in ("/validations/new/", "/sweeps/new/", "/calibrations/new/"):
        assert offered(client.get(url), "architecture") == [team.q_arch.name], url
    assert offered(client.get("/studies/new/"), "architectures") == [team.q_arch.name]
    assert offered(client.get("/architectures/compare/"), "architectures") == [team.q_arch.name]
    p_body = VehicleBody.objects.get(pk=team.arch.body_id)
    p_body.pk = p_body.id = None
    p_body.name, p_body.project = "P's own body", team.p
    p_body.save()
    bodies = set(client.get("/architectures/new/").context["form"].fields["body"].queryset)
    assert team.q_arch.body in bodies and p_body not in bodies
    assert all(b.project_id in (None, team.q.pk) for b in bodies)
    # P's architectures asked for by id: refused next to the field, nothing compared
    response = client.get(team.compare_url())
    assert "architectures" in response.context["form"].errors
    assert team.arch.name not in response.content.decode()
    # the requirements dashboard offers only the outsider's project as a filter
    assert offered(client.get("/requirements/"), "project") == [team.q.name]


def test_a_viewer_sees_no_action_and_a_note(client, team):
    signed_in(client, team.users["viewer"])
    pages = {
        "/studies/new/": 'id="study-form"',
        "/architectures/new/": 'id="architecture-form"',
        "/validations/new/": 'id="validation-form"',
        "/sweeps/new/": 'id="sweep-form"',
        "/calibrations/new/": 'id="calibration-form"',
        f"/sweeps/{team.sweep.uuid}/": 'id="sweep-submit"',
        "/requirements/": 'id="run-all-scenarios"',
        f"/requirements/{team.requirement.pk}/": 'class="run-scenario"',
        team.compare_url(): 'id="run-missing"',
        f"/projects/{team.p.pk}/": 'id="member-form"',
        f"/cycles/{team.cycle.pk}/": 'id="cycle-run-form"',
        "/cycles/": 'id="cycle-form"',
    }
    for url, action in pages.items():
        html = client.get(url).content.decode()
        assert action not in html, url
        if not url.startswith("/projects/"):
            assert "Viewers cannot change this project" in html, url
    signed_in(client, team.users["editor"])
    for url, action in pages.items():
        html = client.get(url).content.decode()
        assert (action in html) == (not url.startswith("/projects/")), url


def test_every_action_is_refused_to_a_viewer_and_an_outsider(client, team):
    before = row_counts()
    for url, data in team.actions():
        signed_in(client, team.users["viewer"])
        response = client.post(url, data())
        assert response.status_code == 403, ("viewer", url, response.status_code)
        signed_in(client, team.users["outsider"])
        response = client.post(url, data())
        if response.status_code not in (403, 404):
            # a form naming P's project or architecture: an unknown choice, on its field
            assert response.status_code in (200, 400), ("outsider", url)
            forms = [
                response.context[n]
                for n in ("form", "fastsim_form", "import_form")
                if n in response.context
            ]
            fields = {f for form in forms for f in form.errors}
            assert fields & {"project", "architecture", "architectures"}, (url, fields)
        assert row_counts() == before, url
    assert not Verification.objects.exists()


def test_an_editor_is_refused_the_members_and_a_viewer_of_p_who_edits_q_p_s_jobs(client, team):
    signed_in(client, team.users["editor"])
    for url, data in team.actions():
        if url.startswith(f"/projects/{team.p.pk}/"):
            assert client.post(url, data()).status_code == 403, url
    mixed = user("mixed", Role.VIEWER, team.p)
    join(mixed, Role.EDITOR, team.q)
    signed_in(client, mixed)
    # P's objects are seen, but the forms offer only what the user may act on: Q's
    for url in ("/validations/new/", "/sweeps/new/", "/calibrations/new/"):
        assert offered(client.get(url), "architecture") == [f"{team.q_arch.name} ({team.q.name})"]
    assert client.get("/studies/new/").context["form"].single_project == team.q
    before = row_counts()
    refused = (
        "/architectures/new/",
        "/architectures/import-fastsim/",
        "/studies/new/",
        "/validations/new/",
        "/sweeps/new/",
        "/calibrations/new/",
        "/requirements/import/",
        "/requirements/scenarios/run/",
        "/architectures/compare/run-missing/",
    )
    for url, data in team.actions():
        if url in refused:
            response = client.post(url, data())
            assert response.status_code == 403, (url, response.status_code)
            assert "viewer" in response.content.decode(), url
    assert row_counts() == before


def test_an_editor_creates_a_study_in_the_project(client, team, no_dispatch):
    signed_in(client, team.users["editor"])
    html = client.get("/studies/new/").content.decode()
    assert f"Project: <strong>{team.p.name}</strong>" in html  # the only one: chosen
    response = client.post(
        "/studies/new/",
        {"name": "Editor study", "architectures": [team.arch.pk], "tests": ["udds"]},
    )
    study = Study.objects.get(name="Editor study")
    assert response.status_code == 302 and response["Location"] == f"/studies/{study.uuid}/"
    assert study.project == team.p and study.runs.count() == 1


def test_an_editor_of_two_projects_chooses_and_errors_sit_on_the_fields(client, team):
    editor = team.users["editor"]
    join(editor, Role.EDITOR, team.q)
    signed_in(client, editor)
    arch = team.arch
    response = client.post(
        "/architectures/new/",
        {
            "name": "Two-project RWD",
            "body": arch.body_id,
            "battery": arch.battery_id,
            "rear_drive_unit": arch.rear_drive_unit_id,
            "strategy": "FR",
        },
    )
    assert "more than one project" in response.context["form"].errors["project"][0]
    assert 'data-field="project"' in response.content.decode()
    response = client.post(
        "/studies/new/",
        {
            "project": team.q.pk,
            "name": "Mixed study",
            "architectures": [arch.pk],
            "tests": ["udds"],
        },
    )
    assert team.p.name in response.context["form"].errors["architectures"][0]
    assert not Study.objects.filter(name="Mixed study").exists()
    # left blank, the project of the architectures
    response = client.post(
        "/studies/new/",
        {"name": "P study", "architectures": [arch.pk], "tests": ["udds"]},
    )
    assert response.status_code == 302
    assert Study.objects.get(name="P study").project == team.p
    # another project's library row is refused next to its field
    q_body = team.q_arch.body
    response = client.post(
        "/architectures/new/",
        {
            "project": team.p.pk,
            "name": "Borrowed body",
            "body": q_body.pk,
            "battery": arch.battery_id,
            "rear_drive_unit": arch.rear_drive_unit_id,
            "strategy": "FR",
        },
    )
    assert "not to this one" in response.context["form"].errors["body"][0]
    assert not Architecture.objects.filter(name="Borrowed body").exists()


def test_the_run_missing_button_submits_into_the_architectures_project(client, team):
    signed_in(client, team.users["editor"])
    response = client.post(
        "/architectures/compare/run-missing/",
        {"architectures": [team.arch.pk, team.other_arch.pk]},
    )
    assert response.status_code == 302
    study = Study.objects.get(name__startswith="Comparison figures")
    assert study.project == team.p
    assert Run.objects.filter(study=study).exists()


def test_the_dashboard_filters_by_project(client, team):
    owner = team.users["owner"]
    join(owner, Role.OWNER, team.q)
    signed_in(client, owner)
    html = client.get("/requirements/").content.decode()
    assert team.requirement.identifier in html and "<th>Project</th>" in html
    response = client.get(f"/requirements/?project={team.q.pk}")
    assert team.requirement.identifier not in response.content.decode()
    assert response.context["total"] == 0
    assert f"project={team.q.pk}" in response.content.decode()  # the export links


def test_owners_manage_the_members_and_the_last_owner_stays(client, team):
    owner, viewer = team.users["owner"], team.users["viewer"]
    signed_in(client, owner)
    response = client.post(f"/projects/{team.p.pk}/members/add/", {"username": "nobody"})
    assert "no user named" in response.context["add_form"].errors["username"][0]
    response = client.post(
        f"/projects/{team.p.pk}/members/add/", {"username": "outsider", "role": Role.EDITOR}
    )
    assert response.status_code == 302
    assert Membership.objects.get(user=team.users["outsider"], project=team.p).role == "editor"
    mine = Membership.objects.get(user=owner, project=team.p)
    response = client.post(
        f"/projects/{team.p.pk}/members/{mine.pk}/role/", {f"member-{mine.pk}-role": "viewer"}
    )
    assert response.status_code == 400
    assert f'data-field="member-{mine.pk}-role"' in response.content.decode()
    response = client.post(f"/projects/{team.p.pk}/members/{mine.pk}/remove/")
    assert response.status_code == 400 and "owner" in response.content.decode()
    mine.refresh_from_db()
    assert mine.role == Role.OWNER
    theirs = Membership.objects.get(user=viewer, project=team.p)
    response = client.post(
        f"/projects/{team.p.pk}/members/{theirs.pk}/role/",
        {f"member-{theirs.pk}-role": "owner"},
    )
    assert response.status_code == 302
    # two owners now: the first may step down, and the project keeps one
    response = client.post(
        f"/projects/{team.p.pk}/members/{mine.pk}/role/", {f"member-{mine.pk}-role": "editor"}
    )
    assert response.status_code == 302
    signed_in(client, viewer)
    response = client.post(f"/projects/{team.p.pk}/members/{mine.pk}/remove/")
    assert response.status_code == 302
    assert not Membership.objects.filter(user=owner, project=team.p).exists()
    signed_in(client, owner)
    assert client.get(f"/projects/{team.p.pk}/").status_code == 404
    assert client.get(f"/studies/{team.study.uuid}/").status_code == 404


def test_a_new_project_makes_its_creator_the_owner(client, team):
    signed_in(client, team.users["viewer"])
    response = client.post("/projects/", {"name": team.p.name})
    assert response.status_code == 400 and "name" in response.context["form"].errors
    response = client.post("/projects/", {"name": "Viewer's own", "description": "mine"})
    project = Project.objects.get(name="Viewer's own")
    assert response.status_code == 302 and response["Location"] == f"/projects/{project.pk}/"
    assert project.memberships.get().role == Role.OWNER
    html = client.get("/projects/").content.decode()
    assert "Viewer&#x27;s own" in html and team.p.name in html
    # now an editor somewhere, the viewer sees the study form, with the new project only
    response = client.get("/studies/new/")
    assert response.context["form"].single_project == project
