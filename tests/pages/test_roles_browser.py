"""In a real browser, the project roles: an outsider gets a 404 on a project's study and finds
none of its objects in the lists; a viewer reads every page but finds no submit button, and a
POST sent from the page anyway is refused with a 403; an editor creates a study from the form;
an owner adds a member on the project page, who then sees the project and its studies."""

from __future__ import annotations

import pytest

from evstudy.projects.models import Membership
from tradestudy.models import Study, Sweep

from .conftest import shoot, sign_in
from .team import make_team, user

pytestmark = pytest.mark.django_db(transaction=True)

POST_FROM_PAGE = """async ([url, fields]) => {
    const token = document.querySelector("input[name=csrfmiddlewaretoken]").value;
    const response = await fetch(url, {
        method: "POST",
        headers: {"X-CSRFToken": token},
        body: new URLSearchParams(fields),
    });
    return response.status;
}"""


@pytest.fixture
def team(runner, live_server):
    return make_team()


@pytest.fixture
def signed_in(browser, live_server):
    """sign_in(username): a page signed in as that user; every context closed at the end."""
    tabs = []

    def sign(username: str):
        tab = sign_in(browser, live_server.url, username)
        tabs.append(tab)
        return tab

    yield sign
    for tab in tabs:
        tab.context.close()
    assert [e for tab in tabs for e in tab.js_errors] == []


def post_from_page(tab, url: str, fields: list[tuple[str, str]]) -> int:
    """POST ``fields`` from the page with its CSRF token, as a script on it could."""
    return tab.evaluate(POST_FROM_PAGE, [url, fields])


def test_an_outsider_gets_a_404_and_none_of_the_projects_objects(signed_in, team):
    tab = signed_in("outsider")
    response = tab.goto(f"{tab.base}/studies/{team.study.uuid}/")
    assert response.status == 404
    for path in (f"/requirements/{team.requirement.pk}/", f"/projects/{team.p.pk}/"):
        assert tab.goto(f"{tab.base}{path}").status == 404, path
    tab.goto(f"{tab.base}/studies/")
    assert team.study.name not in tab.inner_text("main")
    tab.goto(f"{tab.base}/sweeps/")
    assert tab.locator(f"tr[data-sweep='{team.sweep.name}']").count() == 0
    tab.goto(f"{tab.base}/requirements/")
    assert tab.locator("table.requirements tr[data-identifier]").count() == 0
    tab.goto(f"{tab.base}/projects/")
    assert tab.locator("tr[data-project]").all_inner_texts() == [f"{team.q.name}\teditor\t1\t"]
    tab.goto(f"{tab.base}/architectures/compare/")
    labels = tab.locator("#compare-form label").all_inner_texts()
    assert any(team.q_arch.name in label for label in labels)
    assert not any(team.arch.name in label for label in labels)
    shoot(tab, "roles-outsider-compare")


def test_a_viewer_reads_every_page_but_cannot_submit(signed_in, team):
    tab = signed_in("viewer")
    tab.goto(f"{tab.base}/studies/{team.study.uuid}/")
    assert tab.inner_text("h1") == team.study.name
    assert tab.inner_text("#project") == team.p.name

    tab.goto(f"{tab.base}/studies/new/")
    assert tab.locator("#study-form").count() == 0
    assert "Viewers cannot change this project" in tab.inner_text(".viewer-note")
    shoot(tab, "roles-viewer-study-form")

    tab.goto(f"{tab.base}/sweeps/{team.sweep.uuid}/")
    assert tab.locator("#sweep-submit").count() == 0
    assert tab.locator(".viewer-note").count() == 1
    status = post_from_page(tab, f"/sweeps/{team.sweep.uuid}/submit/", [])
    assert status == 403

    tab.goto(f"{tab.base}/requirements/{team.requirement.pk}/")
    assert tab.locator("button.run-scenario").count() == 0
    fields = [("name", "Viewer study"), ("architectures", str(team.arch.pk)), ("tests", "udds")]
    assert post_from_page(tab, "/studies/new/", fields) == 403
    assert post_from_page(tab, f"/test-cases/{team.scenario_case.pk}/run-scenario/", []) == 403

    denied = tab.goto(f"{tab.base}/projects/{team.p.pk}/")
    assert denied.status == 200 and tab.locator("#member-form").count() == 0
    assert tab.inner_text("#your-role") == "viewer"
    assert not Study.objects.filter(name="Viewer study").exists()
    assert Sweep.objects.get(pk=team.sweep.pk).submitted_at is None
    assert not team.scenario_case.verifications.exists()


def test_an_editor_creates_a_study_in_the_project(signed_in, team):
    tab = signed_in("editor")
    tab.goto(f"{tab.base}/studies/new/")
    assert tab.inner_text("#study-form .project-note") == f"Project: {team.p.name}"
    tab.fill("#id_name", "Editor's browser study")
    tab.check(f"#study-form input[name=architectures][value='{team.arch.pk}']")
    tab.check("#study-form input[name=tests][value='hwfet']")
    tab.click("#study-form button[type=submit]")
    tab.wait_for_url("**/studies/*/")
    tab.wait_for_selector("#study[data-status=succeeded]", timeout=60_000)
    assert tab.inner_text("#project") == team.p.name
    study = Study.objects.get(name="Editor's browser study")
    assert study.project == team.p and study.created_by == team.users["editor"]
    shoot(tab, "roles-editor-study")


def test_an_owner_adds_a_member_who_then_sees_the_project(signed_in, team):
    user("newcomer")
    newcomer = signed_in("newcomer")
    assert newcomer.goto(f"{newcomer.base}/studies/{team.study.uuid}/").status == 404
    newcomer.goto(f"{newcomer.base}/projects/")
    assert newcomer.locator("tr[data-project]").count() == 0

    owner = signed_in("owner")
    owner.goto(f"{owner.base}/")
    owner.click("#nav-projects")
    owner.click(f"tr[data-project='{team.p.name}'] a")
    owner.wait_for_selector("#member-form")
    owner.fill("#member-form input[name=username]", "nobody")
    owner.click("#member-form button[type=submit]")
    assert "no user named" in owner.inner_text("#member-form #field-username .error")
    owner.fill("#member-form input[name=username]", "newcomer")
    owner.select_option("#member-form select[name=role]", "viewer")
    owner.click("#member-form button[type=submit]")
    owner.wait_for_selector("tr[data-member=newcomer]")
    assert owner.inner_text("tr[data-member=newcomer] .member-role") == "viewer"
    assert "newcomer added as viewer" in owner.inner_text(".messages")

    # the last owner cannot step down: said next to the role
    mine = Membership.objects.get(user=team.users["owner"], project=team.p)
    owner.select_option(f"#id_member-{mine.pk}-role", "editor")
    owner.click("tr[data-member=owner] .member-role-form button")
    error = owner.locator(f".error[data-field='member-{mine.pk}-role']")
    assert "at least one owner" in error.inner_text()
    shoot(owner, "roles-project-members")

    newcomer.goto(f"{newcomer.base}/projects/")
    assert newcomer.locator(f"tr[data-project='{team.p.name}'] .role").inner_text() == "viewer"
    newcomer.goto(f"{newcomer.base}/studies/")
    newcomer.click(f"tr[data-study='{team.study.name}'] a")
    newcomer.wait_for_url(f"**/studies/{team.study.uuid}/")
    assert newcomer.inner_text("h1") == team.study.name
