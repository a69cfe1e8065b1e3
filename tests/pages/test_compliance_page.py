"""The compliance matrix page: the architectures chosen with a GET form (repeated or
comma-separated), every architecture of the user's projects by default when there are few,
each cell the figure judged with its margin and a link to its run; in a real browser at desktop
and phone widths."""

from __future__ import annotations

from pathlib import Path

import pytest
from django.conf import settings
from django.contrib.auth import get_user_model

from evstudy.projects.models import Project, Role
from requirements_db.reference_data import load_reference_data
from tests.members import join
from tests.requirements_factories import architecture_named
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import Architecture

from .conftest import ARTIFACTS


def simulate_ivm60(*architectures: Architecture) -> list:
    runs = [run_jobs.execute_run(run_jobs.queue_run(a, "ivm60").id) for a in architectures]
    assert [r.status for r in runs] == ["succeeded"] * len(runs)
    return runs


def reference_pair() -> tuple[Architecture, Architecture]:
    return (
        Architecture.objects.get(name__startswith="Architecture 1"),
        Architecture.objects.get(name__startswith="Architecture 2"),
    )


@pytest.mark.django_db
def test_it_shows_the_chosen_architectures_cells_with_margins_and_run_links(client):
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    arch1, arch2 = reference_pair()
    run1, run2 = simulate_ivm60(arch1, arch2)
    client.force_login(join(get_user_model().objects.create_user("engineer"), Role.VIEWER))

    default = client.get("/requirements/compliance/")
    assert default.status_code == 200
    # five architectures in the user's project: all of them, without asking
    assert len(default.context["columns"]) == Architecture.objects.count() == 5

    response = client.get(f"/requirements/compliance/?architectures={arch1.pk},{arch2.pk}")
    assert [c["architecture"] for c in response.context["columns"]] == [arch1, arch2]
    html = response.content.decode()
    assert 'data-test-case="TC-PERF-001"' in html and "IVM to 60 mph ≤ 6.50 s" in html
    assert f'href="/runs/{run1.pk}/"' in html and f'href="/runs/{run2.pk}/"' in html
    (row,) = [r for r in response.context["matrix"].rows if r.test_case.identifier == "TC-PERF-001"]
    one, two = row.cells
    assert (one.status, two.status) == ("passed", "failed")
    assert one.margin_text in html and two.margin_text in html
    assert one.margin_text.startswith("+") and two.margin_text.startswith("-")
    assert 'id="left-out"' in html and "judged by a PSC logic scenario" in html
    repeated = client.get(
        "/requirements/compliance/", {"architectures": [arch1.pk, arch2.pk], "chosen": "1"}
    )
    assert [c["architecture"] for c in repeated.context["columns"]] == [arch1, arch2]


@pytest.mark.django_db
def test_it_asks_for_a_choice_with_many_architectures_and_refuses_an_unseen_one(client):
    user = join(get_user_model().objects.create_user("engineer"), Role.EDITOR)
    mine = [architecture_named(f"Arch {n}") for n in range(7)]
    other = architecture_named("Arch Q", Project.objects.create(name="Q"))
    client.force_login(user)

    asked = client.get("/requirements/compliance/")
    assert asked.context["matrix"] is None and 'id="choose-architectures"' in asked.content.decode()
    refused = client.get(f"/requirements/compliance/?architectures={mine[0].pk},{other.pk}")
    assert refused.context["matrix"] is None
    assert refused.context["form"].errors["architectures"]
    assert "Arch Q" not in refused.content.decode()
    nothing = client.get("/requirements/compliance/", {"chosen": "1"})
    assert "choose at least one architecture" in nothing.content.decode()


@pytest.mark.django_db(transaction=True)
def test_in_a_browser_psc_perf_001_passes_on_architecture_1_and_fails_on_architecture_2(page):
    arch1, arch2 = reference_pair()
    # architecture 1 braked before its regen was switched off, and has not braked since
    braking = run_jobs.execute_run(run_jobs.queue_run(arch1, "braking").id)
    arch1.controller = {**(arch1.controller or {}), "regen": False}
    arch1.save()
    simulate_ivm60(arch1, arch2)
    page.set_viewport_size({"width": 1440, "height": 1000})
    page.goto(f"{page.base}/requirements/")
    page.click("nav >> text=Compliance")
    page.wait_for_url("**/requirements/compliance/")
    for box in page.locator("#compliance-form input[name=architectures]").all():
        box.set_checked(box.get_attribute("value") in (str(arch1.pk), str(arch2.pk)))
    page.click("#compliance-form button[type=submit]")
    page.wait_for_selector("table#compliance")

    row = page.locator('tr[data-requirement="PSC-PERF-001"][data-test-case="TC-PERF-001"]')
    one = row.locator(f'td[data-architecture="{arch1.pk}"]')
    two = row.locator(f'td[data-architecture="{arch2.pk}"]')
    assert one.get_attribute("data-status") == "passed" and "verified" in one.get_attribute("class")
    assert two.get_attribute("data-status") == "failed" and "failed" in two.get_attribute("class")
    assert " s" in one.locator("a.value").inner_text()
    assert one.locator(".margin").inner_text().startswith("+")
    assert two.locator(".margin").inner_text().startswith("-")
    assert "6.50 s" in row.locator("th").inner_text()
    stale = page.locator(f'tr[data-test-case="TC-PERF-003"] td[data-architecture="{arch1.pk}"]')
    assert stale.get_attribute("data-status") == "stale"
    assert "controller.regen" in stale.get_attribute("title")
    assert "provisional" in stale.inner_text()
    assert stale.locator("a.value").get_attribute("href") == f"/runs/{braking.pk}/"
    summary = page.locator(f'td.summary-cell[data-architecture="{arch1.pk}"]')
    assert (summary.get_attribute("data-passed"), summary.get_attribute("data-stale")) == ("1", "1")
    assert "controller.regen" in page.inner_text("#stale-notes")
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "compliance-1440.png"), full_page=True)

    page.set_viewport_size({"width": 390, "height": 844})
    # the page itself does not scroll sideways: the table scrolls in its own box
    assert page.evaluate("document.documentElement.scrollWidth <= window.innerWidth")
    page.screenshot(path=str(ARTIFACTS / "compliance-390.png"), full_page=True)
    one.locator("a.value").click()
    page.wait_for_url("**/runs/*/")
